#include "libspf/obs/GpsFix.h"

#include <mrpt/obs/gnss_messages.h>

#include <cmath>
#include <cstring>

#include "libspf/core/Error.h"

namespace spf
{
namespace
{
// GGA carries the UTC time of day of the fix.
mrpt::obs::gnss::UTC_time utcTimeOfDay(mrpt::Clock::time_point t)
{
	const double secs = mrpt::Clock::toDouble(t);
	const double day = std::fmod(secs, 86400.0);
	mrpt::obs::gnss::UTC_time utc;
	utc.hour = static_cast<uint8_t>(day / 3600.0);
	utc.minute = static_cast<uint8_t>(std::fmod(day, 3600.0) / 60.0);
	utc.sec = std::fmod(day, 60.0);
	return utc;
}
}  // namespace

mrpt::obs::CObservationGPS::Ptr makeGpsObservation(const GpsFix& fix)
{
	using namespace mrpt::obs::gnss;
	const auto& p = fix.position;
	if (!std::isfinite(p.lat_deg) || !std::isfinite(p.lon_deg) || !std::isfinite(p.height_m) ||
		std::abs(p.lat_deg) > 90 || std::abs(p.lon_deg) > 180)
		throw Error("GPS fix: invalid position");
	if (!(fix.sigma_m >= 0) || !std::isfinite(fix.sigma_m)) throw Error("GPS fix: invalid sigma");

	auto obs = mrpt::obs::CObservationGPS::Create();
	obs->sensorLabel = "GPS";
	obs->timestamp = fix.timestamp;
	obs->originalReceivedTimestamp = fix.timestamp;
	obs->has_satellite_timestamp = false;

	Message_NMEA_GGA gga;
	gga.fields.UTCTime = utcTimeOfDay(fix.timestamp);
	gga.fields.latitude_degrees = p.lat_deg;
	gga.fields.longitude_degrees = p.lon_deg;
	gga.fields.altitude_meters = p.height_m;
	gga.fields.orthometric_altitude = p.height_m;
	gga.fields.fix_quality = static_cast<uint8_t>(fix.fixQuality);
	gga.fields.satellitesUsed = static_cast<uint32_t>(fix.satellites);
	gga.fields.thereis_HDOP = true;
	gga.fields.HDOP = static_cast<float>(fix.hdop > 0 ? fix.hdop : fix.sigma_m / kNominalUere);
	obs->setMsg(gga);

	Message_NV_OEM6_BESTPOS best;
	best.fields.solution_stat = nv_oem6_solution_status::SOL_COMPUTED;
	best.fields.position_type = fix.fixQuality == 4 ? nv_oem6_position_type::NARROW_INT
													: nv_oem6_position_type::SINGLE;
	best.fields.lat = p.lat_deg;
	best.fields.lon = p.lon_deg;
	best.fields.hgt = p.height_m;
	best.fields.lat_sigma = static_cast<float>(fix.sigma_m);
	best.fields.lon_sigma = static_cast<float>(fix.sigma_m);
	best.fields.hgt_sigma = static_cast<float>(2.0 * fix.sigma_m);
	best.fields.num_sats_tracked = static_cast<uint8_t>(fix.satellites);
	best.fields.num_sats_sol = static_cast<uint8_t>(fix.satellites);
	obs->setMsg(best);
	return obs;
}

std::optional<GpsFix> readGpsFix(const mrpt::obs::CObservationGPS& obs, double uereIfNoSigma)
{
	using namespace mrpt::obs::gnss;
	if (!obs.hasMsgClass<Message_NMEA_GGA>()) return std::nullopt;
	const auto& gga = obs.getMsgByClass<Message_NMEA_GGA>().fields;
	if (gga.fix_quality == 0) return std::nullopt;

	GpsFix fix;
	fix.timestamp = obs.timestamp;
	fix.position = {gga.latitude_degrees, gga.longitude_degrees, gga.altitude_meters};
	fix.fixQuality = gga.fix_quality;
	fix.satellites = static_cast<int>(gga.satellitesUsed);
	// MRPT reads the GGA fields as raw bytes: a corrupt file can hold any byte in this bool,
	// and loading it as a bool is undefined, so its byte is tested instead.
	unsigned char hdopFlag = 0;
	std::memcpy(&hdopFlag, &gga.thereis_HDOP, 1);
	const bool hasHdop = hdopFlag != 0;
	fix.hdop = hasHdop ? gga.HDOP : 0.0;

	double sigma = -1;
	if (obs.hasMsgClass<Message_NV_OEM6_BESTPOS>())
	{
		const auto& b = obs.getMsgByClass<Message_NV_OEM6_BESTPOS>().fields;
		if (b.lat_sigma > 0 && b.lon_sigma > 0 && std::isfinite(b.lat_sigma) && std::isfinite(b.lon_sigma))
			sigma = std::sqrt(0.5 * (double(b.lat_sigma) * b.lat_sigma + double(b.lon_sigma) * b.lon_sigma));
	}
	if (sigma < 0) sigma = (hasHdop && gga.HDOP > 0 ? gga.HDOP : 1.0) * uereIfNoSigma;
	fix.sigma_m = sigma;
	return fix;
}
}  // namespace spf
