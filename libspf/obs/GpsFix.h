#pragma once
// The GPS fix given to the localiser, and how it travels in MRPT rawlogs.
//
// MRPT 2.5.8's CObservationGPS has no covariance field, so a fix is stored as two messages of
// one observation (sensorLabel "GPS"):
//   - Message_NMEA_GGA: the position (lat/lon/altitude), fix quality, satellites, HDOP;
//   - Message_NV_OEM6_BESTPOS: the same position with lat_sigma / lon_sigma = the stated
//     1-sigma accuracy per horizontal axis [m] (hgt_sigma = 2x that, as receivers report).
// Readers use BESTPOS's sigmas when present, otherwise HDOP x UERE, so rawlogs from real
// receivers that only log GGA still work.

#include <mrpt/core/Clock.h>
#include <mrpt/obs/CObservationGPS.h>

#include <optional>

#include "libspf/geo/GeoOrigin.h"

namespace spf
{
/** The user-equivalent range error [m] assumed when writing the HDOP of a fix whose sigma is
 * known: HDOP = sigma / kNominalUere, so that a reader falling back to HDOP x UERE with this
 * UERE recovers the same sigma. */
constexpr double kNominalUere = 1.0;

struct GpsFix
{
	mrpt::Clock::time_point timestamp{};
	GeodeticPoint position;
	double sigma_m = 1.0;  //!< stated 1-sigma per horizontal axis [m]
	/** NMEA fix quality: 1 = GPS (SPS), 2 = DGPS, 4 = RTK fixed, 5 = RTK float. */
	int fixQuality = 1;
	int satellites = 10;
	/** HDOP to write; <= 0: sigma_m / kNominalUere. */
	double hdop = 0;
};

/** Builds the observation (sensorLabel "GPS", timestamp = fix.timestamp) carrying the fix as
 * GGA + BESTPOS. Throws spf::Error for a non-finite position or a negative sigma. */
mrpt::obs::CObservationGPS::Ptr makeGpsObservation(const GpsFix& fix);

/** Reads the fix of an observation: nullopt if it has no GGA message or GGA says "no fix"
 * (quality 0). sigma_m = RMS of BESTPOS's lat_sigma/lon_sigma when BESTPOS is present with
 * positive sigmas, otherwise HDOP x uereIfNoSigma (HDOP taken as 1 if GGA has none). */
std::optional<GpsFix> readGpsFix(const mrpt::obs::CObservationGPS& obs, double uereIfNoSigma);
}  // namespace spf
