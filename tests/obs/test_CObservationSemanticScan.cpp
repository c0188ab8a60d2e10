#include <catch2/catch.hpp>

#include <mrpt/io/CMemoryStream.h>
#include <mrpt/serialization/CArchive.h>

#include <cstring>
#include <sstream>

#include "libspf/obs/CObservationSemanticScan.h"

using spf::CObservationSemanticScan;
using spf::LandmarkClass;

namespace
{
CObservationSemanticScan sampleScan()
{
	CObservationSemanticScan s;
	s.timestamp = mrpt::Clock::fromDouble(1.0e9 + 3.25);
	s.sensorLabel = "SEMANTIC";
	s.sensorPose = mrpt::poses::CPose3D(0.3, -0.05, 0.4, 0.02, 0.0, 0.0);
	s.maxRange = 4.5f;
	s.beams = {{1.25f, -0.5f, LandmarkClass::Trunk},
			   {2.5f, 0.125f, LandmarkClass::Pole},
			   {3.75f, 1.0f, LandmarkClass::Background},
			   {0.5f, 3.0f, LandmarkClass::Trunk}};
	s.hasGps = true;
	s.gps = {53.2681234567, -0.5245678901, 21.5};
	s.gpsSigma = 1.7;
	s.landmarks = {{1.5f, -1.25f, LandmarkClass::Trunk}, {0.75f, 1.3f, LandmarkClass::Background}};
	return s;
}

mrpt::serialization::CSerializable::Ptr roundTrip(const mrpt::serialization::CSerializable& obj)
{
	mrpt::io::CMemoryStream buf;
	auto out = mrpt::serialization::archiveFrom(buf);
	out << obj;
	buf.Seek(0);
	auto in = mrpt::serialization::archiveFrom(buf);
	return in.ReadObject();
}
}  // namespace

TEST_CASE("CObservationSemanticScan: serialization round trip", "[obs]")
{
	const CObservationSemanticScan s = sampleScan();
	const auto obj = roundTrip(s);
	const auto r = std::dynamic_pointer_cast<CObservationSemanticScan>(obj);
	REQUIRE(r);
	CHECK(r->timestamp == s.timestamp);
	CHECK(r->sensorLabel == "SEMANTIC");
	CHECK(r->sensorPose == s.sensorPose);
	CHECK(r->maxRange == 4.5f);
	REQUIRE(r->beams.size() == s.beams.size());
	for (std::size_t i = 0; i < s.beams.size(); ++i)
	{
		CHECK(r->beams[i].range == s.beams[i].range);
		CHECK(r->beams[i].bearing == s.beams[i].bearing);
		CHECK(r->beams[i].cls == s.beams[i].cls);
	}
	CHECK(r->hasGps);
	CHECK(r->gps.lat_deg == s.gps.lat_deg);
	CHECK(r->gps.lon_deg == s.gps.lon_deg);
	CHECK(r->gps.height_m == s.gps.height_m);
	CHECK(r->gpsSigma == 1.7);
	REQUIRE(r->landmarks.size() == 2);
	CHECK(r->landmarks[0].x == 1.5f);
	CHECK(r->landmarks[0].y == -1.25f);
	CHECK(r->landmarks[0].cls == LandmarkClass::Trunk);
	CHECK(r->landmarks[1].cls == LandmarkClass::Background);
}

TEST_CASE("CObservationSemanticScan: an empty scan without GPS round-trips", "[obs]")
{
	CObservationSemanticScan s;
	s.timestamp = mrpt::Clock::fromDouble(1.0e9);
	const auto r = std::dynamic_pointer_cast<CObservationSemanticScan>(roundTrip(s));
	REQUIRE(r);
	CHECK(r->beams.empty());
	CHECK_FALSE(r->hasGps);
	CHECK(r->maxRange == 5.0f);
}

TEST_CASE("CObservationSemanticScan: unknown versions and classes are refused", "[obs]")
{
	mrpt::io::CMemoryStream buf;
	auto out = mrpt::serialization::archiveFrom(buf);
	out << sampleScan();
	std::vector<unsigned char> bytes(
		static_cast<const unsigned char*>(buf.getRawBufferData()),
		static_cast<const unsigned char*>(buf.getRawBufferData()) + buf.getTotalBytesCount());
	// MRPT's object header: (name length | 0x80), the class name, then the version byte.
	const std::string name = "spf::CObservationSemanticScan";
	REQUIRE(bytes.size() > name.size() + 2);
	REQUIRE(bytes[0] == (name.size() | 0x80));
	REQUIRE(std::memcmp(&bytes[1], name.data(), name.size()) == 0);
	const std::size_t versionAt = 1 + name.size();
	REQUIRE(bytes[versionAt] == 1);  // the current version

	auto readBack = [](std::vector<unsigned char> b) {
		mrpt::io::CMemoryStream in;
		in.assignMemoryNotOwn(b.data(), b.size());
		auto arch = mrpt::serialization::archiveFrom(in);
		arch.ReadObject();
	};
	// The sensor label's length (after the version and the 8-byte timestamp) is checked before
	// anything is allocated for it.
	auto badLabel = bytes;
	const std::uint32_t huge = 0xFFFFFFF0u;
	std::memcpy(&badLabel[versionAt + 1 + 8], &huge, 4);
	CHECK_THROWS_WITH(readBack(badLabel), Catch::Contains("corrupt sensor label length 4294967280"));
	bytes[versionAt] = 9;
	CHECK_THROWS_WITH(readBack(bytes), Catch::Contains("unknown serialization version"));

	// A beam class out of range: the class byte is found as the only byte that differs
	// between two scans that differ only in that class.
	CObservationSemanticScan one;
	one.timestamp = mrpt::Clock::fromDouble(1.0e9);
	one.beams = {{1.0f, 0.0f, LandmarkClass::Pole}};
	CObservationSemanticScan other = one;
	other.beams[0].cls = LandmarkClass::Trunk;
	auto serialize = [](const CObservationSemanticScan& s) {
		mrpt::io::CMemoryStream m;
		auto a = mrpt::serialization::archiveFrom(m);
		a << s;
		const auto* p = static_cast<const unsigned char*>(m.getRawBufferData());
		return std::vector<unsigned char>(p, p + m.getTotalBytesCount());
	};
	auto b1 = serialize(one);
	const auto b2 = serialize(other);
	REQUIRE(b1.size() == b2.size());
	std::size_t diffAt = b1.size(), diffs = 0;
	for (std::size_t i = 0; i < b1.size(); ++i)
		if (b1[i] != b2[i])
		{
			diffAt = i;
			++diffs;
		}
	REQUIRE(diffs == 1);
	CHECK(b1[diffAt] == 2);	 // Pole
	b1[diffAt] = 7;
	CHECK_THROWS_WITH(readBack(b1), Catch::Contains("unknown class 7"));
}

TEST_CASE("CObservationSemanticScan: description and sensor pose", "[obs]")
{
	CObservationSemanticScan s = sampleScan();
	const auto n = s.beamCountByClass();
	CHECK(n[spf::classIndex(LandmarkClass::Trunk)] == 2);
	CHECK(n[spf::classIndex(LandmarkClass::Pole)] == 1);
	CHECK(n[spf::classIndex(LandmarkClass::Background)] == 1);

	std::ostringstream o;
	s.getDescriptionAsText(o);
	const std::string text = o.str();
	CHECK_THAT(text, Catch::Contains("4 beams") && Catch::Contains("1 pole, 2 trunk, 1 background"));
	CHECK_THAT(text, Catch::Contains("lat 53.26812346") && Catch::Contains("sigma 1.7 m"));

	const mrpt::poses::CPose3D p(1, 2, 3, 0.1, 0.2, 0.3);
	s.setSensorPose(p);
	mrpt::poses::CPose3D q;
	s.getSensorPose(q);
	CHECK(q == p);
}
