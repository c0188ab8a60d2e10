#pragma once
// The layout check of a rawlog (CCheckedInputStream's checking pass): walks the objects of
// the file as MRPT 2.5 reads them and names every length field MRPT allocates from before it
// reads what the field counts, so that an implausible one is refused before MRPT allocates:
//  - CObservation2DRangeScan (version 7): beam count, sensor label;
//  - CObservationOdometry (2): sensor label;
//  - CObservationGPS (11): sensor label, message count and lengths (NMEA GGA and NovAtel
//    BESTPOS messages, the ones spf writes and reads; another message type is refused);
//  - CObservation3DRangeScan (10): point count, range image size, intensity and confidence
//    images (CImage 9: size and data length; external file names), the camera models (TCamera
//    6: name), sensor label, external file names, the pixel-label matrix, type names and
//    label names, the extra range layers;
//  - CObservationIMU (4): sensor label;
//  - CObservationImage (4): the camera model (TCamera 6: name), the image (CImage 9), sensor
//    label;
//  - CSensoryFrame (2) and CActionCollection (0): their object counts, then each object;
//  - CActionRobotMovement2D (7): the pose estimate (CPosePDFParticles, CPosePDFSOG: counts;
//    CPosePDFGrid: cell count; CPosePDFGaussian(Inf)), or the odometry increment and its motion
//    model, whose Thrun particle count MRPT samples on reading (bounded, not in the file);
//  - CActionRobotMovement3D (1): its velocity flag and velocity vectors.
// A class is recognised as MRPT recognises it: by its name up to the first NUL byte, in full or
// the part after the last "::" (MRPT reads "Xrpt::obs::CObservation2DRangeScan" as a 2D scan).
// Member objects (poses, cameras, images) are followed by their own header, as MRPT does (it
// reads a member by the member's type, whatever class name the file gives). A version other
// than the one MRPT 2.5 writes is refused (the check could not follow it). Objects of other
// classes are not walked: spf's own semantic scans check their own counts, while MRPT's other
// observations (e.g. point clouds, stereo images) are read unchecked. The walk resumes at the
// next header naming a class above in full.

#include "libspf/core/CCheckedInputStream.h"

namespace spf
{
void checkRawlogLayout(CCheckCursor& cursor);
}  // namespace spf
