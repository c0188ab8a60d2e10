#include <catch2/catch.hpp>

#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/serialization/CArchive.h>

#include <mrpt/img/TCamera.h>
#include <mrpt/io/CFileOutputStream.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CActionRobotMovement3D.h>
#include <mrpt/obs/CObservationIMU.h>
#include <mrpt/obs/CObservationImage.h>
#include <mrpt/obs/TPixelLabelInfo.h>
#include <mrpt/poses/CPosePDFGrid.h>
#include <mrpt/poses/CPosePDFParticles.h>
#include <mrpt/poses/CPosePDFSOG.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>

#include "libspf/core/Error.h"
#include "libspf/io/RawlogFrameReader.h"
#include "libspf/obs/GpsFix.h"
#include "tests/support/TempPath.h"

namespace
{
std::string tempPath(const std::string& name) { return spf::test::scratchPath("rawlogreader_") + name; }

mrpt::Clock::time_point at(double t) { return mrpt::Clock::fromDouble(t); }

mrpt::obs::CObservation2DRangeScan::Ptr scanAt(double t, std::size_t beams = 3)
{
	auto s = mrpt::obs::CObservation2DRangeScan::Create();
	s->sensorLabel = "LIDAR";
	s->timestamp = at(t);
	s->resizeScan(beams);
	for (std::size_t i = 0; i < beams; ++i)
	{
		s->setScanRange(i, 1.0f + 0.01f * i);
		s->setScanRangeValidity(i, true);
	}
	return s;
}

mrpt::obs::CObservationOdometry::Ptr odoAt(double t, double x)
{
	auto o = mrpt::obs::CObservationOdometry::Create();
	o->sensorLabel = "ODOMETRY";
	o->timestamp = at(t);
	o->odometry = mrpt::poses::CPose2D(x, 0, 0);
	return o;
}
mrpt::obs::CObservationGPS::Ptr gpsAt(double t, double lat)
{
	spf::GpsFix fix;
	fix.timestamp = at(t);
	fix.position = {53.27, -0.52, 20.0};
	auto g = spf::makeGpsObservation(fix);
	// makeGpsObservation refuses invalid fixes: set the latitude the way a corrupt file has it.
	auto gga = g->getMsgByClass<mrpt::obs::gnss::Message_NMEA_GGA>();
	gga.fields.latitude_degrees = lat;
	g->setMsg(gga);
	return g;
}

std::string readBytes(const std::string& path)
{
	std::ifstream in(path, std::ios::binary);
	return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const std::string& path, const std::string& bytes)
{
	std::ofstream(path, std::ios::binary) << bytes;
}

// A plain rawlog of two frames (at 1e9 s and 1e9 + 0.1 s), each written by write(archive, t).
template <typename Write>
std::string twoFrameRawlog(const std::string& name, Write write)
{
	const auto path = tempPath(name);
	mrpt::io::CFileOutputStream out(path);
	auto arch = mrpt::serialization::archiveFrom(out);
	for (int k = 0; k < 2; ++k) write(arch, 1e9 + 0.1 * k);
	return path;
}

// A plain (uncompressed) rawlog of `frames` frames: scan, odometry, GPS.
std::string plainRawlog(const std::string& name, int frames, bool sensoryFrames = false)
{
	const auto path = tempPath(name);
	mrpt::io::CFileOutputStream out(path);
	auto arch = mrpt::serialization::archiveFrom(out);
	for (int k = 0; k < frames; ++k)
	{
		const double t = 1e9 + 0.1 * k;
		if (sensoryFrames)
		{
			mrpt::obs::CSensoryFrame sf;
			sf.insert(scanAt(t, 360));
			sf.insert(odoAt(t, 0.1 * k));
			arch << sf;
		}
		else
			arch << *scanAt(t, 360) << *odoAt(t, 0.1 * k) << *gpsAt(t, 53.27);
	}
	return path;
}

std::string errorOf(const std::string& path, bool strict = false)
{
	try
	{
		spf::RawlogFrameReader reader(path, strict);
		spf::RawlogFrame f;
		while (reader.next(f))
		{
		}
	}
	catch (const spf::Error& e)
	{
		return e.what();
	}
	return {};
}

void setU32(std::string& bytes, std::size_t at, std::uint32_t v) { std::memcpy(&bytes[at], &v, 4); }

const std::string kScanHeader = "\xA2mrpt::obs::CObservation2DRangeScan";
}  // namespace

TEST_CASE("rawlog frames: observations grouped by timestamp", "[io]")
{
	const auto path = tempPath("frames.rawlog");
	{
		mrpt::io::CFileGZOutputStream out(path);
		auto arch = mrpt::serialization::archiveFrom(out);
		arch << *scanAt(1e9) << *odoAt(1e9, 0.0);
		auto gps = mrpt::obs::CObservationGPS::Create();
		gps->sensorLabel = "GPS";
		gps->timestamp = at(1e9);
		arch << *gps;
		arch << *scanAt(1e9 + 0.25) << *odoAt(1e9 + 0.25, 0.5);
		arch << *odoAt(1e9 + 0.5, 1.0);
	}
	spf::RawlogFrameReader reader(path);
	spf::RawlogFrame f;
	REQUIRE(reader.next(f));
	CHECK(f.stamp() == Approx(1e9));
	CHECK(f.scan);
	CHECK(f.odometry);
	CHECK(f.gps);
	REQUIRE(reader.next(f));
	CHECK(f.stamp() == Approx(1e9 + 0.25));
	CHECK(f.scan);
	REQUIRE(f.odometry);
	CHECK(f.odometry->odometry.x() == Approx(0.5));
	CHECK_FALSE(f.gps);
	REQUIRE(reader.next(f));
	CHECK_FALSE(f.scan);
	CHECK(f.odometry->odometry.x() == Approx(1.0));
	CHECK_FALSE(reader.next(f));
	CHECK(spf::readRawlogFrames(path).size() == 3);
}

TEST_CASE("rawlog frames: action / sensory-frame layout", "[io]")
{
	const auto path = tempPath("sf.rawlog");
	{
		mrpt::io::CFileGZOutputStream out(path);
		auto arch = mrpt::serialization::archiveFrom(out);
		for (int k = 0; k < 2; ++k)
		{
			mrpt::obs::CActionCollection acts;
			mrpt::obs::CSensoryFrame sf;
			sf.insert(scanAt(10 + k));
			sf.insert(odoAt(10 + k, k));
			arch << acts << sf;
		}
	}
	const auto frames = spf::readRawlogFrames(path);
	REQUIRE(frames.size() == 2);
	CHECK(frames[1].scan);
	CHECK(frames[1].odometry->odometry.x() == Approx(1.0));
}

TEST_CASE("rawlog frames: missing, truncated and timestamp-less files are errors", "[io]")
{
	CHECK_THROWS_AS(spf::RawlogFrameReader(tempPath("missing.rawlog")), spf::Error);
	const auto good = tempPath("good_plain.rawlog");
	{
		mrpt::io::CFileGZOutputStream out(good);
		auto arch = mrpt::serialization::archiveFrom(out);
		for (int k = 0; k < 20; ++k) arch << *scanAt(5 + k);
	}
	// Cut the (gz) file in the middle.
	std::ifstream in(good, std::ios::binary);
	std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
	const auto cut = tempPath("truncated.rawlog");
	std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
	try
	{
		spf::readRawlogFrames(cut);
		FAIL("expected an error for a truncated rawlog");
	}
	catch (const spf::Error& e)
	{
		CHECK(std::string(e.what()).find("truncated.rawlog") != std::string::npos);
	}

	const auto noStamp = tempPath("nostamp.rawlog");
	{
		mrpt::io::CFileGZOutputStream out(noStamp);
		auto arch = mrpt::serialization::archiveFrom(out);
		auto s = scanAt(1);
		s->timestamp = INVALID_TIMESTAMP;
		arch << *s;
	}
	CHECK_THROWS_AS(spf::readRawlogFrames(noStamp), spf::Error);
}

TEST_CASE("rawlog integrity: a beam count larger than the file is an error before any allocation", "[io]")
{
	const auto good = plainRawlog("beams_good.rawlog", 4);
	const auto bytes = readBytes(good);
	const auto scan = bytes.find(kScanHeader);
	REQUIRE(scan != std::string::npos);
	for (const std::uint32_t n : {0x40000000u, 0x7FFFFFFFu, 0xFFFFFFFFu})
	{
		auto bad = bytes;
		setU32(bad, scan + 164, n);
		const auto path = tempPath("beams_bad.rawlog");
		writeBytes(path, bad);
		const auto msg = errorOf(path);
		CAPTURE(n, msg);
		CHECK(msg.find("beams_bad.rawlog: entry 0") != std::string::npos);
		CHECK(msg.find("beam count " + std::to_string(n)) != std::string::npos);
	}
	// Nested in a sensory frame too, and the gzip version of the same.
	const auto sfGood = readBytes(plainRawlog("beams_sf.rawlog", 3, true));
	auto sfBad = sfGood;
	const auto nested = sfBad.find(kScanHeader, sfBad.find(kScanHeader) + 1);
	REQUIRE(nested != std::string::npos);
	setU32(sfBad, nested + 164, 0xFFFFFFFFu);
	const auto sfPath = tempPath("beams_sf_bad.rawlog");
	writeBytes(sfPath, sfBad);
	CHECK(errorOf(sfPath).find("entry 1") != std::string::npos);
	CHECK(errorOf(good).empty());
}

TEST_CASE("rawlog integrity: corrupt label and frame-count lengths name the entry", "[io]")
{
	const auto bytes = readBytes(plainRawlog("label_good.rawlog", 3));
	{
		auto bad = bytes;  // the odometry label of the first frame
		const auto odo = bad.find("\x9Fmrpt::obs::CObservationOdometry");
		REQUIRE(odo != std::string::npos);
		setU32(bad, odo + 80, 0xFFFFFFF0u);
		const auto path = tempPath("label_bad.rawlog");
		writeBytes(path, bad);
		const auto msg = errorOf(path);
		CHECK(msg.find("entry 1") != std::string::npos);
		CHECK(msg.find("label length") != std::string::npos);
	}
	{
		auto bad = readBytes(plainRawlog("count_good.rawlog", 3, true));
		const auto sf = bad.find("\x98mrpt::obs::CSensoryFrame");
		REQUIRE(sf != std::string::npos);
		setU32(bad, sf + 26, 0x7FFFFFFFu);
		const auto path = tempPath("count_bad.rawlog");
		writeBytes(path, bad);
		CHECK(errorOf(path).find("observation count") != std::string::npos);
	}
}

TEST_CASE("rawlog integrity: a cut plain rawlog is a truncation, reported; an error in strict mode", "[io]")
{
	const auto bytes = readBytes(plainRawlog("cut_good.rawlog", 10));
	// Cut at many places inside the last frames: never silently a shorter recording.
	// (frames are all the same size: the shares avoid frame boundaries, where a plain rawlog
	// cut is indistinguishable from a shorter recording)
	for (const double share : {0.35, 0.55, 0.77, 0.93, 0.999})
	{
		const auto path = tempPath("cut.rawlog");
		const auto cut = static_cast<std::size_t>(share * bytes.size());
		writeBytes(path, bytes.substr(0, cut));
		CAPTURE(share);
		spf::RawlogFrameReader reader(path);
		spf::RawlogFrame f;
		std::size_t frames = 0;
		while (reader.next(f)) ++frames;
		REQUIRE(reader.truncation());
		CHECK(reader.truncation()->find("of " + std::to_string(cut)) != std::string::npos);
		CHECK(reader.truncation()->find("after " + std::to_string(reader.framesRead())) != std::string::npos);
		CHECK(frames <= 10);  // the frame the file ended in is returned with what it has
		CHECK(reader.warnings().size() == 1);
		CHECK(errorOf(path, true).find("rawlog truncated") != std::string::npos);
		CHECK(errorOf(path, true).find("complete frames") != std::string::npos);
	}
	// The whole file: no truncation.
	const auto whole = tempPath("whole.rawlog");
	writeBytes(whole, bytes);
	spf::RawlogFrameReader reader(whole, true);
	spf::RawlogFrame f;
	std::size_t frames = 0;
	while (reader.next(f)) ++frames;
	CHECK(frames == 10);
	CHECK_FALSE(reader.truncation());
}

TEST_CASE("rawlog integrity: a gzip rawlog missing its trailer is an error", "[io]")
{
	const auto path = tempPath("trailer.rawlog");
	{
		mrpt::io::CFileGZOutputStream out(path);
		auto arch = mrpt::serialization::archiveFrom(out);
		for (int k = 0; k < 10; ++k) arch << *scanAt(1e9 + k) << *odoAt(1e9 + k, k);
	}
	const auto bytes = readBytes(path);
	for (const std::size_t missing : {1, 4, 8})
	{
		const auto cut = tempPath("trailer_cut.rawlog");
		writeBytes(cut, bytes.substr(0, bytes.size() - missing));
		CAPTURE(missing);
		CHECK(errorOf(cut).find("corrupt or truncated gzip data") != std::string::npos);
	}
	CHECK(errorOf(path).empty());
}

TEST_CASE("rawlog integrity: non-finite odometry and GPS are rejected per observation and counted", "[io]")
{
	const auto path = tempPath("nonfinite.rawlog");
	{
		mrpt::io::CFileOutputStream out(path);
		auto arch = mrpt::serialization::archiveFrom(out);
		const double nan = std::numeric_limits<double>::quiet_NaN();
		const double inf = std::numeric_limits<double>::infinity();
		const double xs[] = {0.0, nan, 0.2, inf, 1e300, 0.5};
		const double lats[] = {53.27, 53.27, nan, inf, 53.27, 91.0};
		for (int k = 0; k < 6; ++k)
			arch << *scanAt(1e9 + k) << *odoAt(1e9 + k, xs[k]) << *gpsAt(1e9 + k, lats[k]);
	}
	spf::RawlogFrameReader reader(path);
	spf::RawlogFrame f;
	std::size_t odometry = 0, gps = 0, frames = 0;
	while (reader.next(f))
	{
		++frames;
		odometry += f.odometry ? 1 : 0;
		gps += f.gps ? 1 : 0;
		if (f.odometry) CHECK(std::isfinite(f.odometry->odometry.x()));
	}
	CHECK(frames == 6);
	CHECK(odometry == 3);
	CHECK(gps == 3);
	CHECK(reader.rejected().odometry == 3);
	CHECK(reader.rejected().gps == 3);
	CHECK(reader.rejected().first.find("entry 4: non-finite odometry") != std::string::npos);
	REQUIRE(reader.warnings().size() == 1);
	CHECK(reader.warnings()[0].find("rejected 3 odometry and 3 GPS") != std::string::npos);
}

TEST_CASE("rawlog integrity: a class name's namespace, a member pose's class name or version do not hide the beam count", "[io]")
{
	// The scan's sensor pose is a member object: MRPT reads it by the member's type, whatever
	// class name the file gives, so the check must too (tests/fuzz/corpus/rawlog/
	// regression_scan_pose_name.rawlog is the fuzzer's version of this).
	const auto bytes = readBytes(plainRawlog("pose_name_good.rawlog", 2));
	const auto scan = bytes.find(kScanHeader);
	REQUIRE(scan != std::string::npos);
	REQUIRE(bytes.compare(scan + 45, 6, "\x94mrpt:") == 0);
	auto check = [&](std::string bad, const std::string& expected) {
		const auto path = tempPath("pose_name_bad.rawlog");
		writeBytes(path, bad);
		const auto msg = errorOf(path);
		CAPTURE(msg);
		CHECK(msg.find("pose_name_bad.rawlog: entry 0 (byte 0 of") != std::string::npos);
		CHECK(msg.find(expected) != std::string::npos);
	};
	auto renamed = bytes;
	renamed[scan + 48] = '\x8e';  // "mr\x8et::poses::CPose3D"
	setU32(renamed, scan + 164, 0xFFFFFFFFu);
	check(renamed, "2D range scan beam count 4294967295 (at byte 164)");
	// MRPT finds a class by the part of its name after the last "::" when the full name is not
	// registered: "Xrpt::obs::CObservation2DRangeScan" is read as a 2D scan, and checked as one
	// (regression_action_pdf_namespace.rawlog: a pose estimate "mrpt\x1a:poses::CPosePDFParticles").
	auto renamedScan = bytes;
	renamedScan[scan + 1] = 'X';
	setU32(renamedScan, scan + 164, 0xFFFFFFFFu);
	check(renamedScan, "2D range scan beam count 4294967295 (at byte 164)");
	// The name ends at a NUL byte for MRPT (regression_action_collection_name.rawlog:
	// "mrpmrpt::obs::CActionCollection\0\x01" read as an action collection).
	const auto nulName = bytes.substr(0, scan) + "\xA4" + kScanHeader.substr(1) + std::string("\0X", 2) +
						 bytes.substr(scan + kScanHeader.size());
	const auto nulPath = tempPath("nul_name.rawlog");
	writeBytes(nulPath, nulName);
	CHECK(errorOf(nulPath, true).empty());	// read as a scan
	auto nulBad = nulName;
	setU32(nulBad, scan + 166, 0xFFFFFFFFu);
	check(nulBad, "2D range scan beam count 4294967295 (at byte 166)");
	auto oldScan = bytes;
	oldScan[scan + 35] = 6;
	check(oldScan, "2D range scan in serialisation version 6, not the version 7");
	auto oldPose = bytes;
	oldPose[scan + 45 + 21] = 2;
	check(oldPose, "2D range scan sensor pose in serialisation version 2, not the version 3");
}

namespace
{
void putU32(std::string& s, std::size_t at, std::uint32_t v) { setU32(s, at, v); }
std::string u32Bytes(std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); }

// The reader's error for `bytes` with the u32 at `fieldAt` set to `value`, written as `name`.
std::string errorWithField(const std::string& bytes, std::size_t fieldAt, std::uint32_t value, const std::string& name)
{
	REQUIRE(fieldAt != std::string::npos);
	auto bad = bytes;
	putU32(bad, fieldAt, value);
	const auto path = tempPath(name);
	writeBytes(path, bad);
	return errorOf(path);
}

// A plain rawlog of two frames with a 2D scan, odometry, GPS and an RGB-D observation (range
// image, colour image, one-byte pixel labels), as spf import writes them.
std::string rgbdRawlog(const std::string& name)
{
	return twoFrameRawlog(name, [](auto& arch, double t) {
		auto cam = mrpt::obs::CObservation3DRangeScan::Create();
		cam->sensorLabel = "CAMLABEL";
		cam->timestamp = at(t);
		cam->hasRangeImage = true;
		cam->rangeImage_setSize(37, 41);
		cam->cameraParams.ncols = cam->cameraParamsIntensity.ncols = 41;
		cam->cameraParams.nrows = cam->cameraParamsIntensity.nrows = 37;
		cam->hasIntensityImage = true;
		cam->intensityImage = mrpt::img::CImage(cv::Mat(2, 3, CV_8UC3, cv::Scalar(1, 2, 3)), mrpt::img::DEEP_COPY);
		auto labels = std::make_shared<mrpt::obs::TPixelLabelInfo<1>>();
		labels->setSize(37, 41);
		labels->setLabelName(0, "TRUNKLABEL");
		cam->pixelLabels = labels;
		arch << *scanAt(t, 10) << *odoAt(t, t - 1e9) << *gpsAt(t, 53.27) << *cam;
	});
}
}  // namespace

TEST_CASE("rawlog integrity: RGB-D observations and GPS messages: corrupt lengths name the field", "[io]")
{
	const auto good = rgbdRawlog("rgbd_good.rawlog");
	{
		spf::RawlogFrameReader reader(good, true);
		spf::RawlogFrame f;
		int frames = 0;
		while (reader.next(f))
		{
			REQUIRE(f.camera);
			CHECK(f.camera->sensorLabel == "CAMLABEL");
			++frames;
		}
		CHECK(frames == 2);
	}
	const auto bytes = readBytes(good);
	const auto cam = bytes.rfind("\xA2mrpt::obs::CObservation3DRangeScan");
	const auto gps = bytes.rfind("\x9Amrpt::obs::CObservationGPS");
	REQUIRE(cam != std::string::npos);
	REQUIRE(gps != std::string::npos);
	auto check = [&](std::size_t fieldAt, std::uint32_t value, const std::string& expected) {
		const auto msg = errorWithField(bytes, fieldAt, value, "rgbd_bad.rawlog");
		CAPTURE(expected, msg);
		CHECK(msg.find("rgbd_bad.rawlog: entry " + std::to_string(fieldAt > cam ? 7 : 6)) != std::string::npos);
		CHECK(msg.find(expected) != std::string::npos);
	};
	const auto dims = u32Bytes(37) + u32Bytes(41);
	check(bytes.find(dims, cam), 0x7FFFFFFFu, "3D range scan range image size 2147483647 x 41");
	{
		// Rows and columns whose byte count passes 2^64 (fuzz_rawlog: 3435973951 x 3650722367, which
		// MRPT sizes as negative ints: a SIGSEGV; regression_range_image_overflow.rawlog).
		auto wide = bytes;
		putU32(wide, bytes.find(dims, cam) + 4, 0xD9999A3Fu);
		const auto msg = errorWithField(wide, bytes.find(dims, cam), 0xCCCCCD3Fu, "rgbd_bad.rawlog");
		CAPTURE(msg);
		CHECK(msg.find("entry 7") != std::string::npos);
		CHECK(msg.find("3D range scan range image size 3435973951 x 3650722367") != std::string::npos);
		CHECK(msg.find("needs more than 2^64 bytes") != std::string::npos);  // not the saturated count
	}
	// The pixel labels: a format byte (1), one byte per pixel, the matrix size.
	const auto labels = bytes.find(std::string("\x01\x01", 2) + dims, cam);
	check(labels == std::string::npos ? labels : labels + 2, 0x7FFFFFFFu, "3D range scan pixel label image size");
	check(bytes.find(u32Bytes(8) + "CAMLABEL", cam), 0xFFFFFFF0u, "3D range scan sensor label length 4294967280");
	check(bytes.find(u32Bytes(10) + "TRUNKLABEL", cam), 0xFFFFFFF0u, "3D range scan pixel label name length");
	check(bytes.find(u32Bytes(std::uint32_t(-3)) + u32Bytes(std::uint32_t(-2)), cam), 0x80000001u,
		  "3D range scan intensity image size 2147483647 x 2");
	const auto gga = bytes.find(u32Bytes(10) + u32Bytes(68), gps);  // NMEA GGA, 68 bytes
	check(gga == std::string::npos ? gga : gga + 4, 0x7FFFFFFFu, "GPS message length 2147483647");
	check(gga, 13, "GPS message type 13: this reader checks NMEA GGA (10) and NovAtel BESTPOS (1042)");
}

namespace
{
// A plain rawlog of two action / sensory-frame pairs; each action collection holds `action`.
std::string actionRawlog(const std::string& name, const mrpt::obs::CAction& action)
{
	const auto path = tempPath(name);
	mrpt::io::CFileOutputStream out(path);
	auto arch = mrpt::serialization::archiveFrom(out);
	for (int k = 0; k < 2; ++k)
	{
		mrpt::obs::CActionCollection acts;
		acts.insert(action);
		mrpt::obs::CSensoryFrame sf;
		sf.insert(scanAt(10 + k));
		sf.insert(odoAt(10 + k, k));
		arch << acts << sf;
	}
	return path;
}

// Reads every frame of `path`; the frame count.
int frameCount(const std::string& path)
{
	spf::RawlogFrameReader reader(path, true);
	spf::RawlogFrame f;
	int frames = 0;
	while (reader.next(f)) ++frames;
	return frames;
}

// `bytes` with the u32 at `fieldAt` set to `value`: the reader's error must name the entry
// (the first by default) and `expected`.
void checkCorruptField(
	const std::string& bytes, std::size_t fieldAt, std::uint32_t value, const std::string& expected, int entry = 0)
{
	const auto msg = errorWithField(bytes, fieldAt, value, "corrupt_field.rawlog");
	CAPTURE(expected, msg);
	const auto where = "corrupt_field.rawlog: entry " + std::to_string(entry) + " (byte ";
	CHECK(msg.find(entry == 0 ? where + "0 of " : where) != std::string::npos);
	CHECK(msg.find(expected) != std::string::npos);
}
}  // namespace

// MRPT reads the actions of an action collection (which spf ignores) in full: their counts
// are walked like the observations', and the Thrun motion model's particle count, which MRPT
// samples on reading although no particle is in the file, is bounded.
TEST_CASE("rawlog integrity: odometry actions: corrupt counts name the field", "[io]")
{
	using mrpt::obs::CActionRobotMovement2D;
	const std::string move2D = "\xA1mrpt::obs::CActionRobotMovement2D";
	SECTION("the Thrun motion model's particle count")
	{
		CActionRobotMovement2D move;
		CActionRobotMovement2D::TMotionModelOptions model;
		model.modelSelection = CActionRobotMovement2D::mmThrun;
		model.thrunModel.nParticlesCount = 300;
		move.computeFromOdometry(mrpt::poses::CPose2D(0.5, 0, 0.1), model);
		const auto good = actionRawlog("action_thrun.rawlog", move);
		CHECK(frameCount(good) == 2);
		const auto bytes = readBytes(good);
		// The increment (a CPose2D member), the model selection and the Gaussian model's six
		// floats precede the particle count.
		const auto pose = bytes.find("mrpt::poses::CPose2D", bytes.find(move2D));
		REQUIRE(pose != std::string::npos);
		const auto count = pose + 20 + 1 + 3 * 8 + 1 + 4 + 6 * 4;
		REQUIRE(bytes.substr(count, 4) == u32Bytes(300));
		// Refused although it is not a length: 2 million particles (64 MB) would be sampled.
		checkCorruptField(bytes, count, 2000000,
						  "odometry action Thrun motion model particle count 2000000 is more than 100000 (at byte " +
							  std::to_string(count) + ")");
		// MRPT samples Thrun's model for any selection but the Gaussian one: another value is
		// refused (regression_action_motion_model.rawlog: 0x4D746F00, 1.1e9 particles).
		checkCorruptField(bytes, count - 4 - 6 * 4, 7,
						  "odometry action motion model 7, neither Gaussian (0) nor Thrun (1) (at byte " +
							  std::to_string(count - 4 - 6 * 4) + ")");
		// The Gaussian model does not use the count.
		auto gaussian = bytes;
		putU32(gaussian, count - 4 - 6 * 4, CActionRobotMovement2D::mmGaussian);
		putU32(gaussian, count, 2000000);
		const auto path = tempPath("action_gaussian.rawlog");
		writeBytes(path, gaussian);
		CHECK(frameCount(path) == 2);
	}
	SECTION("pose estimates: particles, sum of Gaussians, grid")
	{
		// `fieldAfter`: the count's offset after the PDF's version byte.
		auto check = [&](auto pdf, std::size_t fieldAfter, std::uint32_t bad, const std::string& expected) {
			CActionRobotMovement2D move;
			move.estimationMethod = CActionRobotMovement2D::emScan2DMatching;
			move.poseChange = std::make_shared<decltype(pdf)>(pdf);
			const auto good = actionRawlog("action_pdf.rawlog", move);
			CHECK(frameCount(good) == 2);
			const auto bytes = readBytes(good);
			const std::string name = pdf.GetRuntimeClass()->className;
			const auto header = bytes.find(name, bytes.find(move2D));
			REQUIRE(header != std::string::npos);
			checkCorruptField(bytes, header + name.size() + 1 + fieldAfter, bad, expected + " " + std::to_string(bad) + " (at byte");
		};
		// A million particles or modes, 16 million cells: more than the file holds, more than a
		// recording has.
		check(mrpt::poses::CPosePDFParticles(3), 0, 1u << 20, "odometry action pose estimate particle count");
		check(mrpt::poses::CPosePDFSOG(3), 0, 1u << 20, "odometry action pose estimate mode count");
		// Limits and resolutions (8 doubles), sizes (4), left indices (3), then the cells.
		check(mrpt::poses::CPosePDFGrid(-0.5, 1, 0, 0.5, 0.5, 2 * M_PI), 8 * 8 + 4 * 4 + 3 * 4, 1u << 24,
			  "odometry action pose estimate grid cell count");
		// An odometry action read as a scan-matching one: MRPT takes its increment (a CPose2D)
		// for the pose estimate and dereferences a null PDF (regression_action_estimate_class.rawlog).
		CActionRobotMovement2D odometry;
		odometry.computeFromOdometry(mrpt::poses::CPose2D(0.5, 0, 0.1), CActionRobotMovement2D::TMotionModelOptions());
		const auto bytes = readBytes(actionRawlog("action_odometry.rawlog", odometry));
		const auto method = bytes.find(move2D) + move2D.size() + 1;
		REQUIRE(bytes.substr(method, 4) == u32Bytes(CActionRobotMovement2D::emOdometry));
		checkCorruptField(bytes, method, CActionRobotMovement2D::emScan2DMatching,
						  "odometry action pose estimate of class 'mrpt::poses::CPose2D': not a 2D pose PDF");
	}
	SECTION("an action collection holds actions only, a sensory frame observations only")
	{
		// MRPT reads any object there, then dereferences a null action or observation
		// (regression_action_collection_scan.rawlog: a 2D scan in an action collection).
		mrpt::obs::CActionCollection acts;
		acts.insert(CActionRobotMovement2D());
		mrpt::obs::CSensoryFrame sf;
		sf.insert(scanAt(10));
		const auto path = tempPath("elements.rawlog");
		{
			mrpt::io::CFileOutputStream out(path);
			auto arch = mrpt::serialization::archiveFrom(out);
			arch << acts << sf;
		}
		CHECK(frameCount(path) == 1);
		const auto bytes = readBytes(path);
		const auto action = bytes.find(move2D), scan = bytes.find(kScanHeader);
		REQUIRE(action != std::string::npos);
		REQUIRE(scan != std::string::npos);
		// Swap the two objects' places (same lengths are not needed: each is a whole object).
		const auto sfStart = bytes.find("\x98mrpt::obs::CSensoryFrame");
		const std::string actionObj = bytes.substr(action, sfStart - 1 - action);  // up to the collection's end flag
		const auto scanEnd = bytes.size() - 1;	// the sensory frame's end flag
		const std::string scanObj = bytes.substr(scan, scanEnd - scan);
		const auto swapped = bytes.substr(0, action) + scanObj + bytes.substr(sfStart - 1, scan - (sfStart - 1)) +
							 actionObj + bytes.substr(scanEnd);
		const auto swappedPath = tempPath("elements_swapped.rawlog");
		writeBytes(swappedPath, swapped);
		const auto msg = errorOf(swappedPath);
		CAPTURE(msg);
		CHECK(msg.find("elements_swapped.rawlog: entry 0 (byte 0 of") != std::string::npos);
		CHECK(msg.find("action collection element of class 'CObservation2DRangeScan': not an action (at byte " +
					   std::to_string(action) + ")") != std::string::npos);
	}
	SECTION("an entry of the file is an observation, a sensory frame or an action collection")
	{
		// MRPT reads any class as an entry before the reader finds it unexpected: a camera
		// model's name length of 4 GB was allocated (regression_entry_camera_name.rawlog).
		const auto path = tempPath("entry_camera.rawlog");
		{
			mrpt::io::CFileOutputStream out(path);
			auto arch = mrpt::serialization::archiveFrom(out);
			arch << *scanAt(10) << mrpt::img::TCamera();
		}
		const auto msg = errorOf(path);
		CAPTURE(msg);
		CHECK(msg.find("entry_camera.rawlog: entry 1 (byte ") != std::string::npos);
		CHECK(msg.find("an entry of class 'TCamera': not an observation, a sensory frame or an action collection") !=
			  std::string::npos);
	}
	SECTION("3D actions: the velocity vectors")
	{
		mrpt::obs::CActionRobotMovement3D move;
		const auto good = actionRawlog("action_3d.rawlog", move);
		CHECK(frameCount(good) == 2);
		const auto bytes = readBytes(good);
		const auto at = bytes.find("mrpt::obs::CActionRobotMovement3D");
		REQUIRE(at != std::string::npos);
		// After the pose estimate (a CPose3DPDFGaussian: version, a CPose3D member, the
		// covariance's upper triangle, the end flag): 6 velocity flags, then 6 velocities.
		const std::string pdf = "mrpt::poses::CPose3DPDFGaussian";
		const auto flags = bytes.find(pdf, at) + pdf.size() + 1 + (1 + 20 + 1 + 12 * 8 + 1) + 21 * 8 + 1;
		REQUIRE(bytes.substr(flags, 4) == u32Bytes(6));
		checkCorruptField(bytes, flags, 1u << 24, "3D odometry action velocity flag count 16777216 (at byte");
		checkCorruptField(bytes, flags + 4 + 6, 1u << 24,
						  "3D odometry action velocity count 16777216 (at byte");
	}
}

TEST_CASE("rawlog integrity: a file cut inside a length field is a truncation, not a length", "[io]")
{
	// An action collection whose object count holds 2 of its 4 bytes: MRPT's archive accepts the
	// short read and allocated for the half-read count until the memory ran out
	// (regression_action_collection_cut_count.rawlog, found by fuzz_rawlog).
	const std::string path = std::string(SPF_SOURCE_DIR) + "/tests/fuzz/corpus/rawlog/regression_action_collection_cut_count.rawlog";
	spf::RawlogFrameReader reader(path);
	spf::RawlogFrame f;
	std::size_t frames = 0;
	while (reader.next(f)) ++frames;
	CHECK(frames == 0);
	REQUIRE(reader.truncation());
	CHECK(reader.truncation()->find("the file ends inside entry 0 (byte 0 of 32)") != std::string::npos);
	CHECK(errorOf(path, true).find("rawlog truncated") != std::string::npos);

	// The same cut after two whole frames: both are read, then the truncation is reported.
	const auto bytes = readBytes(plainRawlog("cut_count_good.rawlog", 2)) +
					   std::string("\x9c" "mrpt::obs::CActionCollection\x00\x41\x00", 32);
	const auto cut = tempPath("cut_count.rawlog");
	writeBytes(cut, bytes);
	spf::RawlogFrameReader r2(cut);
	frames = 0;
	while (r2.next(f)) ++frames;
	CHECK(frames == 2);
	REQUIRE(r2.truncation());
	CHECK(r2.truncation()->find("after 2 frames") != std::string::npos);
}

namespace
{
// A plain rawlog of two sensory frames, each with a 2D scan, an IMU observation and a colour
// image observation (classes spf does not use but MRPT reads in full, as rosbag2rawlog writes them).
std::string imuImageRawlog(const std::string& name)
{
	return twoFrameRawlog(name, [](auto& arch, double t) {
		auto imu = mrpt::obs::CObservationIMU::Create();
		imu->sensorLabel = "IMULABEL";
		imu->timestamp = at(t);
		imu->set(mrpt::obs::IMU_WZ, 0.5);
		auto img = mrpt::obs::CObservationImage::Create();
		img->sensorLabel = "IMGLABEL";
		img->timestamp = at(t);
		img->cameraParams.cameraName = "CAMNAME";
		img->image = mrpt::img::CImage(cv::Mat(2, 3, CV_8UC3, cv::Scalar(1, 2, 3)), mrpt::img::DEEP_COPY);
		mrpt::obs::CSensoryFrame sf;
		sf.insert(scanAt(t, 10));
		sf.insert(imu);
		sf.insert(img);
		arch << sf;
	});
}
}  // namespace

// MRPT reads an IMU or image observation in full before the reader can ignore it: its
// lengths are walked like the others' (an IMU label length of 0xFFFFFFF0 took 4.2 GB and
// was then read as the end of a cut file, "rawlog has no observations").
TEST_CASE("rawlog integrity: IMU and image observations: corrupt lengths name the field", "[io]")
{
	const auto good = imuImageRawlog("imu_image_good.rawlog");
	const auto frames = spf::readRawlogFrames(good, true);
	REQUIRE(frames.size() == 2);
	for (const auto& f : frames)
	{
		CHECK(f.scan);
		CHECK(f.others.size() == 2);  // the IMU and the image
	}
	const auto bytes = readBytes(good);
	const auto second = bytes.rfind("\x98mrpt::obs::CSensoryFrame");
	REQUIRE(second != std::string::npos);
	checkCorruptField(bytes, bytes.find(u32Bytes(8) + "IMULABEL"), 0xFFFFFFF0u, "IMU sensor label length 4294967280 (at byte");
	checkCorruptField(bytes, bytes.find(u32Bytes(8) + "IMULABEL", second), 0xFFFFFFF0u, "IMU sensor label length", 1);
	checkCorruptField(bytes, bytes.find(u32Bytes(8) + "IMGLABEL"), 0xFFFFFFF0u, "image observation sensor label length 4294967280");
	checkCorruptField(bytes, bytes.find(u32Bytes(7) + "CAMNAME"), 0xFFFFFFF0u, "image observation camera name length 4294967280");
	checkCorruptField(bytes, bytes.find(u32Bytes(std::uint32_t(-3)) + u32Bytes(std::uint32_t(-2))), 0x80000001u,
					  "image observation image size 2147483647 x 2");
	// A version the walk does not follow is refused, not read unchecked.
	checkCorruptField(bytes, bytes.find("CObservationIMU") + 15 - 3, 0x05554D49u, "IMU observation in serialisation version 5");
}
