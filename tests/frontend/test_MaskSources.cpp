#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "libspf/core/Error.h"
#include "libspf/frontend/PngMaskSource.h"
#include "libspf/frontend/YoloSegDecoder.h"
#include "libspf/frontend/YoloSegMaskSource.h"
#include "tests/support/TempPath.h"

using namespace spf;
using namespace spf::frontend;
namespace fs = std::filesystem;

namespace
{
// Hand-made YOLO-seg output for a 640x640 input: nc = 2 (pole, trunk), nm = 2 prototypes of
// 160x160. Prototype 0 is +8 inside proto pixels x 40..59, y 50..99 and -8 elsewhere;
// prototype 1 is +8 in x 100..119, y 20..39.
struct Tensors
{
	cv::Mat det, protos;
};

Tensors makeTensors(bool channelsFirst)
{
	const int nm = 2, nc = 2, C = 4 + nc + nm, N = 12;  // N > C, as in real outputs (8400 > 38)
	int psz[] = {1, nm, 160, 160};
	cv::Mat protos(4, psz, CV_32F, cv::Scalar(-8));
	auto P = [&](int k, int y, int x) -> float& { return protos.ptr<float>()[(k * 160 + y) * 160 + x]; };
	for (int y = 50; y < 100; ++y)
		for (int x = 40; x < 60; ++x) P(0, y, x) = 8;
	for (int y = 20; y < 40; ++y)
		for (int x = 100; x < 120; ++x) P(1, y, x) = 8;
	// candidates: box cx, cy, w, h (input px), score pole, score trunk, coeff0, coeff1
	const float cand[4][C] = {
		{200, 300, 120, 240, 0.05f, 0.90f, 1, 0},  // trunk over prototype 0
		{204, 296, 120, 240, 0.05f, 0.60f, 1, 0},  // duplicate, suppressed by NMS
		{440, 120, 80, 80, 0.80f, 0.10f, 0, 1},	// pole over prototype 1
		{300, 500, 50, 50, 0.10f, 0.15f, 1, 1},	// below the confidence threshold
	};  // candidates 4..11: all zero (no class score)
	int dsz[] = {1, channelsFirst ? C : N, channelsFirst ? N : C};
	cv::Mat det(3, dsz, CV_32F, cv::Scalar(0));
	for (int i = 0; i < 4; ++i)
		for (int c = 0; c < C; ++c) det.ptr<float>()[channelsFirst ? c * N + i : i * C + c] = cand[i][c];
	return {det, protos};
}

cv::Point2d centroid(const cv::Mat1b& m)
{
	const cv::Moments mo = cv::moments(m, true);
	return {mo.m10 / mo.m00, mo.m01 / mo.m00};
}
}  // namespace

TEST_CASE("Letterbox geometry of a 1280x720 image into 640x640", "[frontend]")
{
	const auto lb = Letterbox::fit(1280, 720, 640, 640);
	CHECK(lb.scale == Approx(0.5));
	CHECK(lb.padX == 0);
	CHECK(lb.padY == 140);
	const cv::Mat img(720, 1280, CV_8UC3, cv::Scalar(10, 20, 30));
	const cv::Mat boxed = applyLetterbox(img, lb);
	CHECK(boxed.at<cv::Vec3b>(10, 10) == cv::Vec3b(114, 114, 114));
	CHECK(boxed.at<cv::Vec3b>(320, 320) == cv::Vec3b(10, 20, 30));
	CHECK_THROWS_AS(Letterbox::fit(0, 720, 640, 640), spf::Error);
}

TEST_CASE("YOLO-seg decoding: threshold, NMS, prototype masks back in original pixels", "[frontend]")
{
	const auto lb = Letterbox::fit(1280, 720, 640, 640);
	for (bool channelsFirst : {true, false})
	{
		const auto t = makeTensors(channelsFirst);
		const auto set = decodeYoloSeg(t.det, t.protos, lb, YoloSegOptions{});
		CHECK(set.space == MaskImageSpace::Colour);
		REQUIRE(set.masks.size() == 2);	 // duplicate suppressed, weak one dropped
		const auto& trunk = set.masks[0].cls == LandmarkClass::Trunk ? set.masks[0] : set.masks[1];
		const auto& pole = set.masks[0].cls == LandmarkClass::Pole ? set.masks[0] : set.masks[1];
		REQUIRE(trunk.cls == LandmarkClass::Trunk);
		REQUIRE(pole.cls == LandmarkClass::Pole);
		CHECK(trunk.score == Approx(0.9f));
		CHECK(trunk.mask.size() == cv::Size(1280, 720));
		// Prototype 0 region: input x 160..240, y 200..400 -> original x 320..480, y 120..520.
		const auto ct = centroid(trunk.mask);
		CHECK(ct.x == Approx(400).margin(3));
		CHECK(ct.y == Approx(320).margin(3));
		CHECK(cv::countNonZero(trunk.mask) == Approx(160 * 400).epsilon(0.05));
		CHECK(trunk.mask(320, 300) == 0);
		// Prototype 1: input x 400..480, y 80..160 -> original x 800..960, y -120..40: cut by the
		// image border (the letterbox padding), leaving y 0..40.
		const auto cp = centroid(pole.mask);
		CHECK(cp.x == Approx(880).margin(3));
		CHECK(cp.y == Approx(20).margin(3));
	}
}

TEST_CASE("YOLO-seg decoding: box crop, class map, agnostic NMS and bad tensors", "[frontend]")
{
	const auto lb = Letterbox::fit(1280, 720, 640, 640);
	auto t = makeTensors(true);
	// Shrink the trunk's box to the left half of its prototype region: the mask is cropped.
	t.det.ptr<float>()[2 * 12 + 0] = 40;	// w (channel 2, candidate 0)
	t.det.ptr<float>()[0 * 12 + 0] = 180;  // cx -> box x 160..200
	auto set = decodeYoloSeg(t.det, t.protos, lb, YoloSegOptions{});
	const auto& trunk = set.masks[0].cls == LandmarkClass::Trunk ? set.masks[0] : set.masks[1];
	CHECK(centroid(trunk.mask).x == Approx(360).margin(4));
	// Ignore the model's class 1 (trunk): only the pole remains.
	YoloSegOptions o;
	o.classMap = parseYoloClassMap("pole,-");
	set = decodeYoloSeg(t.det, t.protos, lb, o);
	REQUIRE(set.masks.size() == 1);
	CHECK(set.masks[0].cls == LandmarkClass::Pole);
	CHECK_THROWS_AS(parseYoloClassMap("pole,vine"), spf::Error);
	// Pole box moved onto the trunk's: per-class NMS keeps both, class-agnostic NMS only the trunk.
	auto u = makeTensors(true);
	for (int ch : {0, 1, 2, 3, 6, 7}) u.det.ptr<float>()[ch * 12 + 2] = u.det.ptr<float>()[ch * 12 + 0];  // box, coeffs
	CHECK(decodeYoloSeg(u.det, u.protos, lb, YoloSegOptions{}).masks.size() == 2);
	YoloSegOptions agn;
	agn.classAgnosticNms = true;
	const auto one = decodeYoloSeg(u.det, u.protos, lb, agn);
	REQUIRE(one.masks.size() == 1);
	CHECK(one.masks[0].cls == LandmarkClass::Trunk);
	// Bad shapes.
	int bad[] = {1, 5, 10};
	CHECK_THROWS_AS(decodeYoloSeg(cv::Mat(3, bad, CV_32F, cv::Scalar(0)), t.protos, lb, YoloSegOptions{}), spf::Error);
	CHECK_THROWS_AS(decodeYoloSeg(t.det, cv::Mat(10, 10, CV_32F), lb, YoloSegOptions{}), spf::Error);
}

TEST_CASE("YOLO model source reports a missing or invalid model", "[frontend]")
{
	YoloSegSourceOptions o;
	o.modelPath = spf::test::scratchPath("no-such-model.onnx");
	CHECK_THROWS_AS(YoloSegMaskSource(o), spf::Error);
	o.modelPath = spf::test::scratchPath("not-a-model.onnx");
	std::ofstream(o.modelPath) << "this is not onnx";
	CHECK_THROWS_AS(YoloSegMaskSource(o), spf::Error);
}

TEST_CASE("Mask PNG source: 16-bit instance ids + class table", "[frontend]")
{
	const fs::path dir = spf::test::scratchDir() / "test_mask_png";
	fs::remove_all(dir);
	fs::create_directories(dir);
	cv::Mat1w ids(72, 128, ushort(0));
	ids(cv::Rect(10, 20, 5, 30)).setTo(300);
	ids(cv::Rect(90, 5, 3, 3)).setTo(7);
	REQUIRE(cv::imwrite((dir / "00042.png").string(), ids));
	std::ofstream(dir / "00042.csv") << "id,class,score\n300,trunk,0.8\n7,post\n";
	PngMaskSource src(dir.string());
	MaskRequest req;
	req.frameIndex = 42;
	const auto set = src.masksFor(req);
	CHECK(set.space == MaskImageSpace::Colour);
	REQUIRE(set.masks.size() == 2);
	CHECK(set.masks[0].id == 7);
	CHECK(set.masks[0].cls == LandmarkClass::Pole);
	CHECK(set.masks[0].score == 1.f);
	CHECK(cv::countNonZero(set.masks[0].mask) == 9);
	CHECK(set.masks[1].cls == LandmarkClass::Trunk);
	CHECK(set.masks[1].score == Approx(0.8f));
	CHECK(cv::countNonZero(set.masks[1].mask) == 150);
	// A frame without a PNG has no masks.
	req.frameIndex = 43;
	CHECK(src.masksFor(req).masks.empty());
	CHECK(src.missingFiles().frames == 1);
	CHECK(src.missingFiles().first == dir.string() + "/00043.png");
	// A shared classes.csv serves frames without their own table; keys can be names.
	std::ofstream(dir / "classes.csv") << "id,class\n300,pole\n7,pole\n";
	REQUIRE(cv::imwrite((dir / "rgb_00050.png").string(), ids));
	PngMaskSource shared(dir.string());
	req.frameKey = "rgb_00050";
	const auto s2 = shared.masksFor(req);
	REQUIRE(s2.masks.size() == 2);
	CHECK(s2.masks[1].cls == LandmarkClass::Pole);
}

TEST_CASE("Mask PNG source rejects malformed inputs", "[frontend]")
{
	const fs::path dir = spf::test::scratchDir() / "test_mask_png_bad";
	fs::remove_all(dir);
	fs::create_directories(dir);
	CHECK_THROWS_AS(PngMaskSource((dir / "missing").string()), spf::Error);
	cv::Mat1w ids(8, 8, ushort(0));
	ids(2, 2) = 5;
	ids(3, 3) = 6;
	cv::imwrite((dir / "a.png").string(), ids);
	std::ofstream(dir / "a.csv") << "id,class\n5,trunk\n";	// 6 missing
	PngMaskSource src(dir.string());
	MaskRequest req;
	req.frameKey = "a";
	CHECK_THROWS_WITH(src.masksFor(req), Catch::Contains("instance id 6"));
	std::ofstream(dir / "a.csv") << "id,class\n5,trunk\n6,vine\n";
	CHECK_THROWS_WITH(src.masksFor(req), Catch::Contains("a.csv:3"));
	std::ofstream(dir / "a.csv") << "instance,label\n5,trunk\n";
	CHECK_THROWS_WITH(src.masksFor(req), Catch::Contains("header"));
	cv::imwrite((dir / "b.png").string(), cv::Mat(8, 8, CV_8UC3, cv::Scalar(1, 2, 3)));
	std::ofstream(dir / "b.csv") << "id,class\n";
	req.frameKey = "b";
	CHECK_THROWS_WITH(src.masksFor(req), Catch::Contains("single-channel"));
	std::ofstream(dir / "c.png") << "garbage";
	req.frameKey = "c";
	CHECK_THROWS_AS(src.masksFor(req), spf::Error);
	cv::imwrite((dir / "d.png").string(), ids);	 // no table at all
	req.frameKey = "d";
	CHECK_THROWS_WITH(src.masksFor(req), Catch::Contains("no class table"));
}

TEST_CASE("Mask PNG source refuses what would allocate gigabytes, before allocating", "[frontend]")
{
	const fs::path dir = spf::test::scratchDir() / "test_mask_png_huge";
	fs::remove_all(dir);
	fs::create_directories(dir);
	MaskRequest req;
	// A 68-byte PNG whose header declares 30000 x 30000 16-bit pixels (1.8 GB to decode).
	const fs::path corpus = fs::path(SPF_SOURCE_DIR) / "tests/fuzz/corpus/mask_png";
	fs::copy_file(corpus / "regression_huge_header.png", dir / "a.png");
	std::ofstream(dir / "classes.csv") << "id,class\n1,trunk\n";
	PngMaskSource src(dir.string());
	req.frameKey = "a";
	CHECK_THROWS_WITH(src.masksFor(req), Catch::Contains("a.png: the PNG header gives 30000x30000 pixels"));
	// Not a PNG at all (a JPEG or TIFF would be decoded by content otherwise).
	cv::imwrite((dir / "b.tiff").string(), cv::Mat1b(4, 4, uchar(1)));
	fs::rename(dir / "b.tiff", dir / "b.png");
	req.frameKey = "b";
	CHECK_THROWS_WITH(src.masksFor(req), Catch::Contains("b.png: not a PNG file"));
	// 17 instances of 4096 x 4096 pixels: a full-size mask each would be 272 MiB.
	cv::Mat1w ids(4096, 4096, ushort(0));
	std::ofstream table(dir / "c.csv");
	table << "id,class\n";
	for (int i = 1; i <= 17; ++i)
	{
		ids(i, i) = ushort(i);
		table << i << ",trunk\n";
	}
	table.close();
	REQUIRE(cv::imwrite((dir / "c.png").string(), ids));
	req.frameKey = "c";
	CHECK_THROWS_WITH(src.masksFor(req), Catch::Contains("c.png: more than 16 instances of 4096x4096 pixels"));
	// An id missing from the table is refused at its first pixel, whatever follows.
	std::ofstream(dir / "c.csv") << "id,class\n1,trunk\n";
	CHECK_THROWS_WITH(src.masksFor(req), Catch::Contains("c.png: instance id 2 has no entry"));
}
