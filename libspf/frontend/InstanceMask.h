#pragma once
// Instance masks of one camera frame (one binary mask per detected pole or trunk) and the
// interface every mask source implements.

#include <mrpt/obs/CObservation3DRangeScan.h>
#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "libspf/core/Types.h"

namespace spf::frontend
{
/** Which camera's pixels a mask refers to: the depth camera (CObservation3DRangeScan::
 * rangeImage, cameraParams) or the colour camera (intensityImage, cameraParamsIntensity). */
enum class MaskImageSpace
{
	Depth,
	Colour
};

struct InstanceMask
{
	cv::Mat1b mask;	 //!< non-zero = the instance's pixels; size of the image of `space`
	LandmarkClass cls = LandmarkClass::Trunk;
	float score = 1;  //!< detector confidence (1 when unknown)
	int id = 0;	 //!< instance id in its source (label index, PNG value, detection index)
	/** Optional bounds: all non-zero pixels lie inside (empty = anywhere). Lets consumers
	 * scan a box instead of the whole image. */
	cv::Rect bounds;
};

struct InstanceMaskSet
{
	MaskImageSpace space = MaskImageSpace::Depth;
	std::vector<InstanceMask> masks;
};

/** What a mask source may use to find the masks of a frame. */
struct MaskRequest
{
	const mrpt::obs::CObservation3DRangeScan* obs = nullptr;	 //!< the RGB-D observation, if any
	std::string frameKey;  //!< dataset frame name (e.g. the colour image's file stem)
	long frameIndex = -1;  //!< dataset frame number, when there is no key
	cv::Mat colour;	 //!< colour image (BGR) if the caller has it outside `obs`
};

/** Frames a mask source looked for a file of and found none: they have no masks. */
struct MissingMaskFiles
{
	std::size_t frames = 0;
	std::string first;	//!< the first file looked for and not found
};

class IMaskSource
{
   public:
	virtual ~IMaskSource() = default;
	/** Masks of one frame; an empty set when the frame has none (never an error by itself:
	 * frames without images or detections are normal). Malformed inputs throw spf::Error. */
	virtual InstanceMaskSet masksFor(const MaskRequest& request) = 0;
	virtual std::string describe() const = 0;
	/** Frames without a mask file so far (sources that read no per-frame files: none). */
	virtual MissingMaskFiles missingFiles() const { return {}; }
};

/** "trunk", "Trunk#3", "pole_12", "post 2" -> class; other names -> nullopt. */
std::optional<LandmarkClass> classFromLabelName(const std::string& name);

}  // namespace spf::frontend
