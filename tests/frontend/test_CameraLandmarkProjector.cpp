#include <catch2/catch.hpp>

#include <cmath>
#include <mrpt/math/CMatrixDynamic.h>  // TPixelLabelInfo.h needs it first
#include <mrpt/obs/TPixelLabelInfo.h>

#include "libspf/core/Error.h"
#include "libspf/frontend/CameraLandmarkProjector.h"
#include "libspf/frontend/MaskSourceFactory.h"
#include "libspf/frontend/RawlogMaskSource.h"
#include "libspf/frontend/SemanticScanBuilder.h"
#include "libspf/frontend/SyntheticScan.h"

using namespace spf;
using namespace spf::frontend;
using mrpt::poses::CPose3D;

namespace
{
mrpt::img::TCamera pinhole(unsigned w, unsigned h, double f, double cx, double cy)
{
	mrpt::img::TCamera c;
	c.ncols = w;
	c.nrows = h;
	c.setIntrinsicParamsFromValues(f, f, cx, cy);
	return c;
}
mrpt::img::TCamera d435Depth() { return pinhole(848, 480, 419.92, 426.27, 241.27); }
mrpt::img::TCamera colourCam() { return pinhole(1280, 720, 905.0, 641.5, 362.3); }

// First hit of a ray (origin o, direction dir, depth-camera frame) with a vertical cylinder
// (centre cx, cy, radius r, z in [z0, z1]) or a wall x = wallX. Returns the ray parameter.
struct Scene
{
	double cx = 3.0, cy = 0.4, r = 0.05, z0 = -0.5, z1 = 1.0, wallX = 8.0;
	double hit(const double o[3], const double d[3], bool& onCylinder) const
	{
		onCylinder = false;
		double best = (wallX - o[0]) / d[0];
		const double a = d[0] * d[0] + d[1] * d[1];
		const double b = 2 * (d[0] * (o[0] - cx) + d[1] * (o[1] - cy));
		const double c = (o[0] - cx) * (o[0] - cx) + (o[1] - cy) * (o[1] - cy) - r * r;
		const double disc = b * b - 4 * a * c;
		if (disc >= 0)
		{
			const double t = (-b - std::sqrt(disc)) / (2 * a);
			const double z = o[2] + t * d[2];
			if (t > 0 && t < best && z >= z0 && z <= z1) best = t, onCylinder = true;
		}
		return best;
	}
};

// Depth image of the scene in the depth camera + the cylinder's mask in depth pixels.
CameraFrame renderDepth(const Scene& s, cv::Mat1b& mask)
{
	CameraFrame f;
	f.depthCamera = d435Depth();
	f.colourCamera = colourCam();
	const auto& K = f.depthCamera;
	f.depth = cv::Mat1f(int(K.nrows), int(K.ncols), 0.f);
	mask = cv::Mat1b(f.depth.size(), uchar(0));
	const double o[3] = {0, 0, 0};
	for (int r = 0; r < f.depth.rows; ++r)
		for (int c = 0; c < f.depth.cols; ++c)
		{
			const double d[3] = {1, (K.cx() - c) / K.fx(), (K.cy() - r) / K.fy()};
			bool cyl;
			f.depth(r, c) = float(s.hit(o, d, cyl));  // x component of d is 1: t = depth
			if (cyl) mask(r, c) = 255;
		}
	return f;
}

// The cylinder's mask as seen by the colour camera at frame.colourWrtDepth.
cv::Mat1b renderColourMask(const Scene& s, const CameraFrame& f)
{
	const auto& K = f.colourCamera;
	cv::Mat1b mask(int(K.nrows), int(K.ncols), uchar(0));
	const auto& P = f.colourWrtDepth;
	for (int v = 0; v < mask.rows; ++v)
		for (int u = 0; u < mask.cols; ++u)
		{
			double o[3], e[3];
			P.composePoint(0, 0, 0, o[0], o[1], o[2]);
			P.composePoint((u - K.cx()) / K.fx(), (v - K.cy()) / K.fy(), 1.0, e[0], e[1], e[2]);
			const double d[3] = {e[0] - o[0], e[1] - o[1], e[2] - o[2]};
			bool cyl;
			s.hit(o, d, cyl);
			if (cyl) mask(v, u) = 255;
		}
	return mask;
}
}  // namespace

TEST_CASE("Pinhole projection of a depth-image mask lands on the landmark", "[frontend]")
{
	const Scene s;
	cv::Mat1b mask;
	CameraFrame f = renderDepth(s, mask);
	f.depthOnRobot = CPose3D(0.35, -0.1, 0.6, 0, 0, 0);
	InstanceMaskSet set;
	set.space = MaskImageSpace::Depth;
	set.masks.push_back({mask, LandmarkClass::Trunk, 0.9f, 1});
	TCameraProjectorOptions o;
	o.surfaceToCentre = s.r;
	CameraProjectionStats st;
	const auto lms = CameraLandmarkProjector(o).project(f, set, &st);
	REQUIRE(lms.size() == 1);
	CHECK(st.projected == 1);
	CHECK(lms[0].cls == LandmarkClass::Trunk);
	// Robot frame truth: the camera's offset added.
	CHECK(lms[0].x == Approx(3.35).margin(0.01));
	CHECK(lms[0].y == Approx(0.3).margin(0.01));
	// Without the surface offset the point is the trunk's front surface, r closer.
	const auto front = CameraLandmarkProjector().project(f, set);
	CHECK(std::hypot(front[0].x - 0.35, front[0].y + 0.1) ==
		  Approx(std::hypot(3.0, 0.4) - s.r).margin(0.01));
}

TEST_CASE("Masks in the colour image use the colour intrinsics and the depth registration", "[frontend]")
{
	const Scene s;
	cv::Mat1b depthMask;
	CameraFrame f = renderDepth(s, depthMask);
	// Colour camera 5 cm to the right of the depth camera (MRPT: -y), optical axes parallel.
	f.colourWrtDepth = CPose3D(0, -0.05, 0, -M_PI / 2, 0, -M_PI / 2);
	f.depthOnRobot = CPose3D(0.2, 0, 0.5, 0.1, 0, 0);  // camera yawed 0.1 rad on the robot
	InstanceMaskSet set;
	set.space = MaskImageSpace::Colour;
	set.masks.push_back({renderColourMask(s, f), LandmarkClass::Pole, 1.f, 7});
	REQUIRE(cv::countNonZero(set.masks[0].mask) > 500);
	TCameraProjectorOptions o;
	o.surfaceToCentre = s.r;
	for (auto bp : {BearingPixel::MaskCentroid, BearingPixel::DepthPixel})
	{
		o.bearingPixel = bp;
		const auto lms = CameraLandmarkProjector(o).project(f, set);
		REQUIRE(lms.size() == 1);
		double tx, ty, tz;
		f.depthOnRobot.composePoint(s.cx, s.cy, 0, tx, ty, tz);
		CHECK(std::hypot(lms[0].x - tx, lms[0].y - ty) < 0.02);
		CHECK(lms[0].cls == LandmarkClass::Pole);
	}
	// Using the depth intrinsics on colour pixels (the reference code's mistake) would be far off.
	InstanceMaskSet wrong = set;
	wrong.space = MaskImageSpace::Depth;
	CHECK_THROWS_AS(CameraLandmarkProjector().project(f, wrong), spf::Error);  // size mismatch is caught
}

TEST_CASE("Percentile statistic resists stray near pixels; the minimum does not", "[frontend]")
{
	const Scene s;
	cv::Mat1b mask;
	CameraFrame f = renderDepth(s, mask);
	// Five mask pixels with a bogus 1.0 m depth (flying pixels at the mask edge).
	std::vector<cv::Point> px;
	cv::findNonZero(mask, px);
	for (int k = 0; k < 5; ++k) f.depth(px[std::size_t(k) * 7]) = 1.0f;
	InstanceMaskSet set;
	set.masks.push_back({mask, LandmarkClass::Trunk, 1.f, 1});
	const auto mn = CameraLandmarkProjector().project(f, set);
	TCameraProjectorOptions o;
	o.depthPercentile = 10;
	const auto p10 = CameraLandmarkProjector(o).project(f, set);
	REQUIRE(mn.size() == 1);
	REQUIRE(p10.size() == 1);
	CHECK(mn[0].x < 1.1);
	CHECK(p10[0].x == Approx(3.0 - s.r).margin(0.05));
}

TEST_CASE("Masks without enough valid depth or with a low score are dropped", "[frontend]")
{
	const Scene s;
	cv::Mat1b mask;
	CameraFrame f = renderDepth(s, mask);
	f.depth.setTo(0.f, mask);  // no depth on the trunk
	InstanceMaskSet set;
	set.masks.push_back({mask, LandmarkClass::Trunk, 1.f, 1});
	CameraProjectionStats st;
	CHECK(CameraLandmarkProjector().project(f, set, &st).empty());
	CHECK(st.tooFewDepthPixels == 1);
	cv::Mat1b m2;
	f = renderDepth(s, m2);
	set.masks[0].score = 0.1f;
	TCameraProjectorOptions o;
	o.minScore = 0.2;
	CHECK(CameraLandmarkProjector(o).project(f, set, &st).empty());
	CHECK(st.lowScore == 1);
	o.depthPercentile = 100;
	CHECK_THROWS_AS(CameraLandmarkProjector(o), spf::Error);
}

TEST_CASE("A rendered landmark labels the right LiDAR beams (camera -> BEV -> semantic scan)", "[frontend]")
{
	const Scene s;	// trunk at (3.0, 0.4) in the camera frame
	cv::Mat1b mask;
	CameraFrame f = renderDepth(s, mask);
	f.depthOnRobot = CPose3D(0.3, 0, 0.6, 0, 0, 0);
	InstanceMaskSet set;
	set.masks.push_back({mask, LandmarkClass::Trunk, 1.f, 1});
	TCameraProjectorOptions po;
	po.surfaceToCentre = s.r;
	const auto lms = CameraLandmarkProjector(po).project(f, set);
	REQUIRE(lms.size() == 1);

	// LiDAR 0.1 m behind the base sees the same trunk (robot (3.3, 0.4) -> sensor (3.4, 0.4))
	// and a second trunk that the camera did not detect.
	SyntheticScanSpec spec;
	spec.circles = {{3.4, 0.4, s.r, LandmarkClass::Trunk}, {1.0, -2.0, 0.05, LandmarkClass::Trunk}};
	spec.segments = {{-3, 3, 3, 3}};
	spec.rangeNoise = 0.005;
	std::vector<int> hits;
	auto scan = renderSyntheticScan(spec, &hits);
	scan.sensorPose = CPose3D(-0.1, 0, 0.3, 0, 0, 0);
	TSemanticScanBuilderOptions bo;
	bo.maxBackgroundBeams = 0;
	bo.semanticRadius = 0.3;
	const auto out = SemanticScanBuilder(bo).build(scan, lms);
	int onTrunk = 0, labelled = 0;
	for (std::size_t i = 0, k = 0; i < scan.size(); ++i)
	{
		if (!scan.valid[i] || scan.ranges[i] > 4.0) continue;
		const auto& b = out.beams[k++];
		REQUIRE(b.bearing == scan.angles[i]);
		if (hits[i] == 0)
		{
			CHECK(b.cls == LandmarkClass::Trunk);
			++onTrunk;
		}
		if (hits[i] == 1) CHECK(b.cls == LandmarkClass::Background);  // undetected: background
		labelled += b.cls == LandmarkClass::Trunk;
	}
	CHECK(onTrunk >= 5);
	// The wall within 0.3 m of the trunk does not exist here: only the trunk's own beams are semantic.
	CHECK(labelled == onTrunk);
}

TEST_CASE("Rawlog pixel labels become instance masks with classes from the label names", "[frontend]")
{
	mrpt::obs::CObservation3DRangeScan obs;
	obs.sensorLabel = "CAMERA";
	obs.hasRangeImage = true;
	obs.rangeImage.setZero(48, 64);
	obs.cameraParams.ncols = 64;
	obs.cameraParams.nrows = 48;
	auto labels = std::make_shared<mrpt::obs::TPixelLabelInfo<2>>();
	labels->setSize(48, 64);
	labels->setLabelName(0, "trunk#1");
	labels->setLabelName(3, "pole_2");
	labels->setLabelName(5, "canopy");
	for (int r = 10; r < 20; ++r) labels->setLabel(r, 5, 0);
	for (int c = 30; c < 33; ++c) labels->setLabel(40, c, 3), labels->setLabel(40, c, 5);
	obs.pixelLabels = labels;
	RawlogMaskSource src;
	MaskRequest req;
	req.obs = &obs;
	const auto set = src.masksFor(req);
	CHECK(set.space == MaskImageSpace::Depth);
	REQUIRE(set.masks.size() == 2);
	CHECK(set.masks[0].cls == LandmarkClass::Trunk);
	CHECK(cv::countNonZero(set.masks[0].mask) == 10);
	CHECK(set.masks[0].mask(15, 5) == 255);
	CHECK(set.masks[1].cls == LandmarkClass::Pole);
	CHECK(cv::countNonZero(set.masks[1].mask) == 3);
	// No labels: no masks. Labels of an unrelated size: error.
	mrpt::obs::CObservation3DRangeScan plain;
	req.obs = &plain;
	CHECK(src.masksFor(req).masks.empty());
	labels->setSize(10, 10);
	req.obs = &obs;
	CHECK_THROWS_AS(src.masksFor(req), spf::Error);
}

TEST_CASE("CObservation3DRangeScan -> camera frame: units, ranges vs depths, size checks", "[frontend]")
{
	mrpt::obs::CObservation3DRangeScan obs;
	CHECK_THROWS_AS(cameraFrameFrom(obs), spf::Error);	// no range image
	obs.hasRangeImage = true;
	obs.rangeImage.setZero(480, 848);
	obs.cameraParams = d435Depth();
	obs.rangeUnits = 0.001f;
	obs.rangeImage(241, 426) = 2500;
	obs.rangeImage(0, 0) = 2500;
	auto f = cameraFrameFrom(obs);
	CHECK(f.depth(241, 426) == Approx(2.5f));
	CHECK(f.depth(0, 0) == Approx(2.5f));
	obs.range_is_depth = false;	 // Euclidean ranges: the corner pixel's depth is smaller
	f = cameraFrameFrom(obs);
	CHECK(f.depth(241, 426) == Approx(2.5f).margin(1e-4));
	CHECK(f.depth(0, 0) < 2.2f);
	obs.cameraParams.ncols = 640;
	CHECK_THROWS_AS(cameraFrameFrom(obs), spf::Error);
}

TEST_CASE("Rawlog observation with pixel labels -> mask source factory -> BEV landmark", "[frontend]")
{
	const Scene s;
	cv::Mat1b mask;
	const CameraFrame f = renderDepth(s, mask);
	mrpt::obs::CObservation3DRangeScan obs;
	obs.sensorLabel = "CAMERA";
	obs.hasRangeImage = true;
	obs.rangeUnits = 0.001f;
	obs.rangeImage_setSize(f.depth.rows, f.depth.cols);
	for (int r = 0; r < f.depth.rows; ++r)
		for (int c = 0; c < f.depth.cols; ++c) obs.rangeImage(r, c) = uint16_t(std::lround(f.depth(r, c) * 1000));
	obs.cameraParams = f.depthCamera;
	obs.cameraParamsIntensity = f.colourCamera;
	obs.sensorPose = CPose3D(0.3, 0, 0.6, 0, 0, 0);
	auto labels = std::make_shared<mrpt::obs::TPixelLabelInfo<1>>();
	labels->setSize(f.depth.rows, f.depth.cols);
	labels->setLabelName(0, "trunk");
	for (int r = 0; r < mask.rows; ++r)
		for (int c = 0; c < mask.cols; ++c)
			if (mask(r, c)) labels->setLabel(r, c, 0);
	obs.pixelLabels = labels;

	TMaskSourceOptions mo;	// rawlog by default
	auto src = makeMaskSource(mo);
	TCameraProjectorOptions po;
	po.surfaceToCentre = s.r;
	const auto lms = cameraLandmarks(obs, *src, CameraLandmarkProjector(po));
	REQUIRE(lms.size() == 1);
	CHECK(lms[0].x == Approx(3.3).margin(0.01));
	CHECK(lms[0].y == Approx(0.4).margin(0.01));

	mo.source = "png";
	CHECK_THROWS_WITH(makeMaskSource(mo), Catch::Contains("directory"));
	mo.source = "yolo";
	CHECK_THROWS_WITH(makeMaskSource(mo), Catch::Contains("model"));
	mo.source = "sam";
	CHECK_THROWS_AS(makeMaskSource(mo), spf::Error);
}
