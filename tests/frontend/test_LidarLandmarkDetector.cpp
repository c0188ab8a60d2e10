#include <catch2/catch.hpp>

#include <cmath>
#include <mrpt/config/CConfigFileMemory.h>

#include "libspf/core/Error.h"
#include "libspf/frontend/CircleFit.h"
#include "libspf/frontend/DetectionEvaluation.h"
#include "libspf/frontend/LidarLandmarkDetector.h"
#include "libspf/frontend/MapLandmarkClassifier.h"
#include "libspf/frontend/SyntheticScan.h"

using namespace spf;
using namespace spf::frontend;

TEST_CASE("Fixed-radius fit puts the centre behind the points", "[frontend]")
{
	const auto f = fitCircleFixedRadius({{1.98, -0.01}, {1.98, 0.01}}, 0.04);
	REQUIRE(f.ok);
	CHECK(std::hypot(f.cx, f.cy) > 1.98);
	CHECK(f.cx == Approx(2.0163).margin(0.005));
	CHECK(f.cy == Approx(0.0).margin(1e-6));
}

TEST_CASE("A single trunk in free space is found at its centre", "[frontend]")
{
	SyntheticScanSpec spec;
	spec.circles = {{2.0, 0.5, 0.05, LandmarkClass::Trunk}};
	spec.rangeNoise = 0.003;
	const auto det = LidarLandmarkDetector().detectInSensorFrame(renderSyntheticScan(spec));
	REQUIRE(det.size() == 1);
	CHECK(std::hypot(det[0].x - 2.0, det[0].y - 0.5) < 0.03);
	CHECK(det[0].numPoints >= 5);
}

TEST_CASE("The diameter comes from the angle the returns span and tells posts from trunks", "[frontend]")
{
	for (const double range : {1.0, 2.0, 3.0})
	{
		SyntheticScanSpec spec;
		spec.circles = {{range, 0.6, 0.055, LandmarkClass::Pole}, {range, -0.6, 0.025, LandmarkClass::Trunk}};
		spec.rangeNoise = 0.005;
		TLidarLandmarkDetectorOptions o;
		o.classifyByDiameter = true;
		const auto det = LidarLandmarkDetector(o).detectInSensorFrame(renderSyntheticScan(spec));
		REQUIRE(det.size() == 2);
		const auto& post = det[0].y > 0 ? det[0] : det[1];
		const auto& trunk = det[0].y > 0 ? det[1] : det[0];
		// Within one beam step at the object's distance.
		const double beam = std::hypot(range, 0.6) * 0.0058;
		INFO("range " << range << ": post " << 2 * post.radius << " trunk " << 2 * trunk.radius);
		CHECK(std::abs(2 * post.radius - 0.11) <= beam);
		CHECK(std::abs(2 * trunk.radius - 0.05) <= beam);
		CHECK(post.cls == LandmarkClass::Pole);
		CHECK(trunk.cls == LandmarkClass::Trunk);
	}
	// Off by default: the class is left to the map.
	SyntheticScanSpec spec;
	spec.circles = {{2.0, 0.6, 0.055, LandmarkClass::Pole}};
	const auto det = LidarLandmarkDetector().detectInSensorFrame(renderSyntheticScan(spec));
	REQUIRE(det.size() == 1);
	CHECK_FALSE(det[0].cls.has_value());
}

TEST_CASE("Walls and large objects are not landmarks", "[frontend]")
{
	SyntheticScanSpec spec;
	spec.segments = {{2, -1, 2, 1}, {-1, 2.5, -0.4, 2.5}};
	spec.circles = {{0, -1.5, 0.2, LandmarkClass::Trunk}};	// 40 cm: a tank, not a trunk
	const auto det = LidarLandmarkDetector().detectInSensorFrame(renderSyntheticScan(spec));
	CHECK(det.empty());
}

TEST_CASE("A trunk right in front of a wall is not isolated and is rejected", "[frontend]")
{
	SyntheticScanSpec spec;
	spec.segments = {{2.05, -2, 2.05, 2}};	// 1 cm behind the trunk's back
	spec.circles = {{2.0, 0.0, 0.04, LandmarkClass::Trunk}};
	spec.rangeNoise = 0.002;
	CHECK(LidarLandmarkDetector().detectInSensorFrame(renderSyntheticScan(spec)).empty());
}

TEST_CASE("The sensor pose moves detections into the robot frame", "[frontend]")
{
	SyntheticScanSpec spec;
	spec.circles = {{2.0, 0.0, 0.05, LandmarkClass::Trunk}};
	spec.rangeNoise = 0.002;
	auto scan = renderSyntheticScan(spec);
	scan.sensorPose = mrpt::poses::CPose3D(0.3, 0.1, 0.5, M_PI / 2, 0, 0);
	const auto det = LidarLandmarkDetector().detect(scan);
	REQUIRE(det.size() == 1);
	CHECK(det[0].x == Approx(0.3).margin(0.03));  // sensor x axis = robot y axis
	CHECK(det[0].y == Approx(2.1).margin(0.03));
}

namespace
{
struct SyntheticResult
{
	DetectionScore score;
	int classified = 0, classCorrect = 0;
};

SyntheticResult runScenes(const LidarLandmarkDetector& det, int scenes, double noise, double dropout = 0)
{
	SyntheticResult res;
	for (int s = 0; s < scenes; ++s)
	{
		auto spec = vineyardScene(std::uint64_t(1000 + s));
		spec.rangeNoise = noise;
		spec.dropout = dropout;
		std::vector<int> hits;
		const auto scan = renderSyntheticScan(spec, &hits);
		std::vector<int> beamsOn(spec.circles.size(), 0);
		for (int h : hits)
			if (h >= 0) ++beamsOn[std::size_t(h)];
		std::vector<ReferenceLandmark> ref;
		for (std::size_t i = 0; i < spec.circles.size(); ++i)
		{
			const auto& c = spec.circles[i];
			const double r = std::hypot(c.x, c.y);
			// Required: inside the detection range with >= 3 returns; the rest may be found.
			ref.push_back({c.x, c.y, c.cls, r > 0.5 && r < 3.8 && beamsOn[i] >= 3});
		}
		res.score += scoreDetections(det.detectInSensorFrame(scan), ref, 0.1);
	}
	return res;
}
}  // namespace

TEST_CASE("Synthetic vineyard scans: recall and precision on trunks and posts", "[frontend]")
{
	const LidarLandmarkDetector det;
	const auto r = runScenes(det, 60, 0.01);
	INFO("recall " << r.score.recall() << " precision " << r.score.precision() << " trunks "
				   << r.score.classRecall(LandmarkClass::Trunk) << " posts " << r.score.classRecall(LandmarkClass::Pole)
				   << " mean error " << r.score.meanMatchError());
	CHECK(r.score.recall() >= 0.95);
	CHECK(r.score.precision() >= 0.95);
	CHECK(r.score.classRecall(LandmarkClass::Trunk) >= 0.95);
	CHECK(r.score.classRecall(LandmarkClass::Pole) >= 0.95);
	CHECK(r.score.meanMatchError() < 0.03);
}

TEST_CASE("Synthetic vineyard scans with 2 cm noise and 10 % dropped returns", "[frontend]")
{
	const auto r = runScenes(LidarLandmarkDetector(), 60, 0.02, 0.10);
	INFO("recall " << r.score.recall() << " precision " << r.score.precision() << " trunks "
				   << r.score.classRecall(LandmarkClass::Trunk) << " posts " << r.score.classRecall(LandmarkClass::Pole)
				   << " mean error " << r.score.meanMatchError());
	CHECK(r.score.recall() >= 0.80);
	CHECK(r.score.precision() >= 0.90);
	CHECK(r.score.meanMatchError() < 0.05);
}

TEST_CASE("Map-matching classifier takes the nearest map landmark's class", "[frontend]")
{
	std::vector<Landmark> map = {{10, 5, LandmarkClass::Pole, 0, "p"}, {11.4, 5, LandmarkClass::Trunk, 0, "t"}};
	std::vector<BevLandmark> dets(3);
	dets[0].x = 2.0, dets[0].y = 0.1;  // robot at (10,3) heading +y: robot x -> map +y, y -> map -x
	dets[1].x = 2.0, dets[1].y = -1.35;
	dets[2].x = 3.0, dets[2].y = 0.0;  // nothing there
	const mrpt::poses::CPose2D pose(10, 3, M_PI / 2);
	MapClassifierOptions o;
	o.dropUnmatched = true;
	const MapLandmarkClassifier mc(map, o);
	CHECK(mc.classify(dets, pose) == 2);
	REQUIRE(dets.size() == 2);
	CHECK(dets[0].cls == LandmarkClass::Pole);
	CHECK(dets[1].cls == LandmarkClass::Trunk);
	CHECK_THROWS_AS(MapLandmarkClassifier(map, MapClassifierOptions{0.0}), spf::Error);
}

TEST_CASE("Detector options: ini loading and bad values", "[frontend]")
{
	mrpt::config::CConfigFileMemory cfg;
	cfg.write("det", "max_range", 5.0);
	cfg.write("det", "min_points", 3);
	TLidarLandmarkDetectorOptions o;
	o.loadFromConfigFile(cfg, "det");
	CHECK(o.maxRange == 5.0);
	CHECK(o.minPoints == 3);
	cfg.write("det", "max_range", 0.1);
	CHECK_THROWS_AS(o.loadFromConfigFile(cfg, "det"), spf::Error);
	PlanarScan bad;
	bad.angles = {0.f, 0.1f};
	bad.ranges = {1.f};
	bad.valid = {1, 1};
	CHECK_THROWS_AS(LidarLandmarkDetector().detect(bad), spf::Error);
	bad.ranges = {1.f, std::nanf("")};
	CHECK_THROWS_AS(LidarLandmarkDetector().detect(bad), spf::Error);
}

TEST_CASE("Detection scoring: one-to-one matches, absorbed references, classes per reference class", "[frontend]")
{
	std::vector<BevLandmark> det(4);
	det[0].x = 1.0, det[0].y = 0.05, det[0].cls = LandmarkClass::Pole;	 // near ref 0 (a trunk): wrong class
	det[1].x = 1.02, det[1].y = 0.0;  // also near ref 0: ref 0 is taken by the nearer det[1]
	det[2].x = 3.0, det[2].y = 0.0;	// near the uncounted ref 2: absorbed
	det[3].x = 5.0, det[3].y = 5.0;	// nothing near: false positive
	const std::vector<ReferenceLandmark> ref = {{1.0, 0.0, LandmarkClass::Trunk, true},
		{2.0, 0.0, LandmarkClass::Pole, true}, {3.0, 0.02, LandmarkClass::Trunk, false}};
	std::vector<DetectionMatch> m;
	const auto s = scoreDetections(det, ref, 0.3, &m);
	REQUIRE(m.size() == 1);
	CHECK(m[0].detection == 1);
	CHECK(m[0].reference == 0);
	CHECK(s.truePositives == 1);
	CHECK(s.falsePositives == 2);  // det[0] (ref 0 taken) and det[3]
	CHECK(s.falseNegatives == 1);  // ref 1
	CHECK(s.meanMatchError() == Approx(0.02));
	CHECK(s.classified == 0);
	det[1].cls = LandmarkClass::Pole;
	const auto c = scoreDetections(det, ref, 0.3);
	CHECK(c.classified == 1);
	CHECK(c.classCorrect == 0);
	CHECK(c.classifiedByClass[classIndex(LandmarkClass::Trunk)] == 1);
	CHECK(c.correctByClass[classIndex(LandmarkClass::Trunk)] == 0);
}
