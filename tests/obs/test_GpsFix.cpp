#include <catch2/catch.hpp>

#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/obs/gnss_messages.h>
#include <mrpt/serialization/CArchive.h>

#include "libspf/core/Error.h"
#include "libspf/obs/GpsFix.h"
#include "tests/support/TempPath.h"

using mrpt::obs::CObservationGPS;
using namespace mrpt::obs::gnss;

namespace
{
spf::GpsFix sampleFix()
{
	spf::GpsFix f;
	f.timestamp = mrpt::Clock::fromDouble(1.0e9 + 12.5);
	f.position = {53.2681234567, -0.5245678901, 21.5};
	f.sigma_m = 1.414;
	f.fixQuality = 1;
	f.satellites = 9;
	return f;
}
}  // namespace

TEST_CASE("GpsFix: GGA + BESTPOS carry position and stated sigma", "[obs]")
{
	const auto obs = spf::makeGpsObservation(sampleFix());
	CHECK(obs->sensorLabel == "GPS");
	CHECK(mrpt::Clock::toDouble(obs->timestamp) == Approx(1.0e9 + 12.5));
	REQUIRE(obs->hasMsgClass<Message_NMEA_GGA>());
	REQUIRE(obs->hasMsgClass<Message_NV_OEM6_BESTPOS>());
	// MRPT's message structs are packed: their fields are read into values, as a CHECK would
	// bind a reference to a misaligned double (UBSan).
	const auto& gga = obs->getMsgByClass<Message_NMEA_GGA>().fields;
	const double lat = gga.latitude_degrees, lon = gga.longitude_degrees, sec = gga.UTCTime.sec;
	const unsigned quality = gga.fix_quality, satellites = gga.satellitesUsed;
	CHECK(lat == 53.2681234567);
	CHECK(lon == -0.5245678901);
	CHECK(quality == 1);
	CHECK(satellites == 9u);
	CHECK(sec == Approx(std::fmod(1.0e9 + 12.5, 60.0)));
	const auto& best = obs->getMsgByClass<Message_NV_OEM6_BESTPOS>().fields;
	const float latSigma = best.lat_sigma, lonSigma = best.lon_sigma;
	CHECK(latSigma == Approx(1.414f));
	CHECK(lonSigma == Approx(1.414f));

	const auto back = spf::readGpsFix(*obs, 99.0);
	REQUIRE(back.has_value());
	CHECK(back->position.lat_deg == 53.2681234567);
	CHECK(back->position.lon_deg == -0.5245678901);
	CHECK(back->position.height_m == 21.5);
	CHECK(back->sigma_m == Approx(1.414).epsilon(1e-6));
	CHECK(back->timestamp == obs->timestamp);
}

TEST_CASE("GpsFix: survives serialization to a gz stream", "[obs]")
{
	const std::string path = spf::test::scratchPath("gpsfix_roundtrip.gz");
	{
		mrpt::io::CFileGZOutputStream out(path);
		auto arch = mrpt::serialization::archiveFrom(out);
		arch << *spf::makeGpsObservation(sampleFix());
	}
	mrpt::io::CFileGZInputStream in(path);
	auto arch = mrpt::serialization::archiveFrom(in);
	auto obj = arch.ReadObject();
	auto gps = std::dynamic_pointer_cast<CObservationGPS>(obj);
	REQUIRE(gps);
	const auto fix = spf::readGpsFix(*gps, 99.0);
	REQUIRE(fix);
	CHECK(fix->sigma_m == Approx(1.414).epsilon(1e-6));
	CHECK(fix->position.lat_deg == 53.2681234567);
}

TEST_CASE("GpsFix: falls back to HDOP x UERE without BESTPOS", "[obs]")
{
	auto obs = spf::makeGpsObservation(sampleFix());
	obs->messages.erase(NV_OEM6_BESTPOS);
	REQUIRE_FALSE(obs->hasMsgClass<Message_NV_OEM6_BESTPOS>());
	obs->getMsgByClass<Message_NMEA_GGA>().fields.HDOP = 1.5f;
	auto fix = spf::readGpsFix(*obs, 2.0);
	REQUIRE(fix);
	CHECK(fix->sigma_m == Approx(3.0));

	// HDOP written from the sigma with the nominal UERE: the fallback recovers the sigma.
	auto plain = spf::makeGpsObservation(sampleFix());
	plain->messages.erase(NV_OEM6_BESTPOS);
	fix = spf::readGpsFix(*plain, spf::kNominalUere);
	REQUIRE(fix);
	CHECK(fix->sigma_m == Approx(1.414).epsilon(1e-6));

	obs->getMsgByClass<Message_NMEA_GGA>().fields.thereis_HDOP = false;
	fix = spf::readGpsFix(*obs, 2.5);
	REQUIRE(fix);
	CHECK(fix->sigma_m == Approx(2.5));
}

TEST_CASE("GpsFix: no GGA or no fix gives nothing; bad input throws", "[obs]")
{
	CObservationGPS empty;
	CHECK_FALSE(spf::readGpsFix(empty, 1.0).has_value());

	auto obs = spf::makeGpsObservation(sampleFix());
	obs->getMsgByClass<Message_NMEA_GGA>().fields.fix_quality = 0;
	CHECK_FALSE(spf::readGpsFix(*obs, 1.0).has_value());

	auto bad = sampleFix();
	bad.position.lat_deg = std::nan("");
	CHECK_THROWS_AS(spf::makeGpsObservation(bad), spf::Error);
	bad = sampleFix();
	bad.sigma_m = -1;
	CHECK_THROWS_AS(spf::makeGpsObservation(bad), spf::Error);
}
