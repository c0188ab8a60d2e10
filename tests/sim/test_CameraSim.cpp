#include <catch2/catch.hpp>

#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/obs/T3DPointsProjectionParams.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "SimTestWorlds.h"
#include "libspf/frontend/CameraLandmarkProjector.h"
#include "libspf/frontend/RawlogMaskSource.h"
#include "libspf/sim/CameraSim.h"
#include "libspf/sim/World.h"

using namespace spf::sim;

namespace
{
struct Scene
{
	World world;
	TruthSample pose;
	double trunkX = 0, trunkY = 0, radius = 0;
};

// A robot at (2, -1) heading 100 deg; a trunk `fwd` m ahead and `left` m to its left.
Scene sceneWithTrunk(double fwd, double left, double diameter, spf::LandmarkClass cls = spf::LandmarkClass::Trunk)
{
	Scene s;
	s.pose.x = 2;
	s.pose.y = -1;
	s.pose.yaw = 100 * M_PI / 180;
	const double c = std::cos(s.pose.yaw), sn = std::sin(s.pose.yaw);
	s.trunkX = s.pose.x + c * fwd - sn * left;
	s.trunkY = s.pose.y + sn * fwd + c * left;
	s.radius = diameter / 2;
	WorldParams wp;
	wp.trunkDiameterMin = wp.trunkDiameterMax = diameter;
	wp.postDiameterMin = wp.postDiameterMax = diameter;
	std::mt19937_64 rng(1);
	s.world = buildWorld(test::siteWithLandmarks({{s.trunkX, s.trunkY}}, cls), wp, rng);
	return s;
}

CameraParams exactCamera()
{
	CameraParams p;
	p.depthNoiseAt1m = 0;
	p.missTrunk = p.missPole = p.confusion = p.falsePositives = 0;
	p.maskMorphPx = 0;
	p.x = 0.35;
	p.y = 0.05;	 // off-centre mount: a sign error in y would show
	p.z = 0.7;
	return p;
}
}  // namespace

TEST_CASE("CameraSim: a trunk's mask and minimum depth project back to its position (pinhole)", "[sim]")
{
	for (const auto& [fwd, left] : {std::pair{3.0, 0.6}, std::pair{2.0, -0.9}, std::pair{5.5, 1.3}})
	{
		const Scene s = sceneWithTrunk(fwd, left, 0.08);
		const CameraParams cp = exactCamera();
		const CameraSim cam(s.world, cp);
		std::mt19937_64 rng(5);
		const CameraFrame f = cam.render(s.pose, rng);
		REQUIRE(f.detections.size() == 1);
		const Detection& d = f.detections.front();
		CHECK(d.cls == spf::LandmarkClass::Trunk);
		CHECK(d.landmark == 0);
		// The paper's BEV projection: min depth under the mask, bearing of the mask centroid.
		double sumU = 0;
		int n = 0;
		for (int r = 0; r < d.box.height; ++r)
			for (int c = 0; c < d.box.width; ++c)
				if (d.mask.at<std::uint8_t>(r, c)) sumU += d.box.x + c, ++n;
		REQUIRE(n > 100);
		const double u = sumU / n;
		const double depth = d.minDepth;
		// Camera frame (MRPT: x forward, y left): x = depth, y = (cx - u) depth / fx.
		const double camFwd = depth, camLeft = (cp.cx - u) * depth / cp.fx;
		// Robot frame, then the world.
		const double rf = cp.x + camFwd, rl = cp.y + camLeft;
		const double c = std::cos(s.pose.yaw), sn = std::sin(s.pose.yaw);
		const double px = s.pose.x + c * rf - sn * rl, py = s.pose.y + sn * rf + c * rl;
		// The minimum depth is the depth of the trunk's front (closest to the image plane), so the
		// centre is at depth d_min + r on the ray through the mask centroid.
		const double cDepth = depth + s.radius;
		const double crf = cp.x + cDepth, crl = cp.y + (cp.cx - u) * cDepth / cp.fx;
		const double cxw = s.pose.x + c * crf - sn * crl, cyw = s.pose.y + sn * crf + c * crl;
		INFO("trunk at fwd " << fwd << " left " << left);
		CHECK(std::hypot(cxw - s.trunkX, cyw - s.trunkY) < 0.02);
		// The paper's BEV point (depth d_min on the centroid ray) lies on the trunk's front side:
		// within r + 2 cm of the centre, and nearer to the camera than the centre.
		const double camX = s.pose.x + c * cp.x - sn * cp.y, camY = s.pose.y + sn * cp.x + c * cp.y;
		const double dist = std::hypot(s.trunkX - camX, s.trunkY - camY);
		CHECK(std::hypot(px - s.trunkX, py - s.trunkY) < s.radius + 0.02);
		CHECK(std::hypot(px - camX, py - camY) < dist);
		CHECK(dist > depth);

		// MRPT's own unprojection of the min-depth pixel, with the observation's sensorPose,
		// lands on the trunk's surface: the observation's conventions are MRPT's.
		const auto obs = cam.toObservation(f, mrpt::Clock::fromDouble(1e9));
		REQUIRE(obs->hasPixelLabels());
		CHECK(obs->pixelLabels->getLabelName(0) == "trunk/1");  // the importer's "<class>/<id>"
		mrpt::maps::CSimplePointsMap pts;
		mrpt::obs::T3DPointsProjectionParams pp;
		pp.takeIntoAccountSensorPoseOnRobot = true;
		obs->unprojectInto(pts, pp);
		double best = 1e9;
		int labelled = 0;
		for (int r = 0; r < cp.height; ++r)
			for (int col = 0; col < cp.width; ++col)
				if (obs->pixelLabels->checkLabel(r, col, 0)) ++labelled;
		CHECK(labelled == n);
		for (std::size_t i = 0; i < pts.size(); ++i)
		{
			float x, y, z;
			pts.getPoint(i, x, y, z);
			if (z < 0.05) continue;	 // ground points
			const double wx = s.pose.x + c * x - sn * y, wy = s.pose.y + sn * x + c * y;
			best = std::min(best, std::abs(std::hypot(wx - s.trunkX, wy - s.trunkY) - s.radius));
			CHECK(std::abs(std::hypot(wx - s.trunkX, wy - s.trunkY) - s.radius) < 0.01);
		}
		CHECK(best < 0.005);
	}
}

TEST_CASE("CameraSim: trunks are as tall as they are, the ground is below the horizon", "[sim]")
{
	const Scene s = sceneWithTrunk(3.0, 0.0, 0.1, spf::LandmarkClass::Pole);
	CameraParams cp = exactCamera();
	cp.y = 0;
	const CameraSim cam(s.world, cp);
	std::mt19937_64 rng(1);
	const CameraFrame f = cam.render(s.pose, rng);
	REQUIRE(f.detections.size() == 1);
	const Detection& d = f.detections.front();
	CHECK(d.cls == spf::LandmarkClass::Pole);
	const double z1 = s.world.cylinders[0].z1;
	const double depth = d.minDepth;
	// Top row of the mask: where the ray reaches the top of the pole.
	const double vTop = cp.cy - (z1 - cp.z) * cp.fy / depth;
	CHECK(std::abs(d.box.y - vTop) <= 2.0);
	// Bottom of the mask: the ground line of the pole's front.
	const double vBottom = cp.cy + cp.z * cp.fy / depth;
	CHECK(std::abs(d.box.y + d.box.height - 1 - std::min<double>(vBottom, cp.height - 1)) <= 2.0);
	// Above the horizon and beside the pole there is nothing: depth 0; below, the ground.
	CHECK(f.depth.at<std::uint16_t>(10, 5) == 0);
	const int v = cp.height - 1;
	const double groundDepth = cp.z * cp.fy / (v - cp.cy);
	CHECK(f.depth.at<std::uint16_t>(v, 5) == static_cast<std::uint16_t>(std::lround(groundDepth * 1000)));
}

TEST_CASE("CameraSim: detector error rates follow their configuration", "[sim]")
{
	// A row of 40 trunks beside the robot's line of sight.
	std::vector<std::pair<double, double>> row;
	for (int k = 0; k < 40; ++k) row.emplace_back(1.2, 1.0 + 0.2 * k);
	WorldParams wp;
	std::mt19937_64 wrng(2);
	const World w = buildWorld(test::siteWithLandmarks(row), wp, wrng);
	CameraParams cp = exactCamera();
	cp.maxInstances = 32;
	cp.missTrunk = 0.4;
	cp.confusion = 0.1;
	const CameraSim cam(w, cp);
	TruthSample pose;
	pose.yaw = M_PI / 2;  // looking along +y, the row 1.2 m to the right
	long visible = 0, detected = 0, confused = 0;
	for (int k = 0; k < 300; ++k)
	{
		std::mt19937_64 rng(100 + k);
		const CameraFrame f = cam.render(pose, rng);
		visible += f.visibleInstances;
		for (const auto& d : f.detections)
		{
			REQUIRE(d.landmark >= 0);
			++detected;
			if (d.cls != d.trueCls) ++confused;
		}
	}
	REQUIRE(visible > 2000);
	CHECK(1.0 - static_cast<double>(detected) / visible == Approx(0.4).margin(0.03));
	CHECK(static_cast<double>(confused) / detected == Approx(0.1).margin(0.02));
}


TEST_CASE("CameraSim: the front-end's camera path puts simulated trunks where they are", "[sim]")
{
	// Two rows of 6 cm trunks either side of a corridor; the robot drives along it.
	std::vector<std::pair<double, double>> trunks;
	for (int k = 0; k < 12; ++k)
	{
		trunks.emplace_back(-1.25, 1.0 + 1.1 * k);
		trunks.emplace_back(1.25, 1.5 + 1.1 * k);
	}
	WorldParams wp;
	wp.trunkDiameterMin = wp.trunkDiameterMax = 0.06;
	std::mt19937_64 wrng(3);
	const World w = buildWorld(test::siteWithLandmarks(trunks), wp, wrng);
	const CameraSim cam(w, exactCamera());
	spf::frontend::TCameraProjectorOptions opts;
	opts.surfaceToCentre = 0.03;
	const spf::frontend::CameraLandmarkProjector projector(opts);
	int projected = 0;
	for (double y : {-1.0, 0.0, 2.5})
	{
		TruthSample pose;
		pose.x = 0.1;
		pose.y = y;
		pose.yaw = M_PI / 2 + 0.1;
		std::mt19937_64 rng(9);
		const auto obs = cam.toObservation(cam.render(pose, rng), mrpt::Clock::fromDouble(1e9));
		const auto frame = spf::frontend::cameraFrameFrom(*obs);
		const auto masks = spf::frontend::masksFromPixelLabels(*obs, std::nullopt);
		for (const auto& lm : projector.project(frame, masks))
		{
			REQUIRE(lm.cls);
			CHECK(*lm.cls == spf::LandmarkClass::Trunk);
			const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
			const double wx = pose.x + c * lm.x - s * lm.y, wy = pose.y + s * lm.x + c * lm.y;
			double best = 1e9;
			for (const auto& [tx, ty] : trunks) best = std::min(best, std::hypot(wx - tx, wy - ty));
			CHECK(best < 0.02);
			++projected;
		}
	}
	CHECK(projected > 20);
}

namespace
{
// A row of 40 posts or trunks 1.2 m to the right of a robot at the origin looking along +y.
World rowWorld(spf::LandmarkClass cls)
{
	std::vector<std::pair<double, double>> row;
	for (int k = 0; k < 40; ++k) row.emplace_back(1.2, 1.0 + 0.2 * k);
	WorldParams wp;
	std::mt19937_64 wrng(2);
	return buildWorld(test::siteWithLandmarks(row, cls), wp, wrng);
}

TruthSample lookingAlongRow()
{
	TruthSample pose;
	pose.yaw = M_PI / 2;
	return pose;
}
}  // namespace

TEST_CASE("CameraSim: pole misses and false positives follow their configuration", "[sim]")
{
	const World w = rowWorld(spf::LandmarkClass::Pole);
	CameraParams cp = exactCamera();
	cp.missPole = 0.5;
	cp.missTrunk = 0.0;	 // must not apply to poles
	cp.falsePositives = 1.5;
	const CameraSim cam(w, cp);
	long visible = 0, detected = 0, falsePositives = 0;
	const int frames = 300;
	for (int k = 0; k < frames; ++k)
	{
		std::mt19937_64 rng(500 + k);
		const CameraFrame f = cam.render(lookingAlongRow(), rng);
		REQUIRE(static_cast<int>(f.detections.size()) < cp.maxInstances);	 // nothing capped away
		visible += f.visibleInstances;
		for (const auto& d : f.detections)
		{
			if (d.landmark < 0)
			{
				++falsePositives;
				CHECK(d.trueCls == spf::LandmarkClass::Background);
				CHECK(d.box.area() > 0);
				CHECK(cv::countNonZero(d.mask) > 0);
				continue;
			}
			CHECK(d.trueCls == spf::LandmarkClass::Pole);
			++detected;
		}
	}
	REQUIRE(visible > 1500);
	CHECK(1.0 - static_cast<double>(detected) / visible == Approx(0.5).margin(0.04));
	// Poisson mean 1.5 per frame: the standard error over 300 frames is 0.07.
	CHECK(static_cast<double>(falsePositives) / frames == Approx(1.5).margin(0.25));
}

TEST_CASE("CameraSim: masks are eroded or dilated by up to mask_morph_px, uniformly", "[sim]")
{
	const World w = rowWorld(spf::LandmarkClass::Trunk);
	CameraParams cp = exactCamera();
	cp.maskMorphPx = 2;
	const CameraSim cam(w, cp);
	std::map<int, int> byK;	 // erosion (< 0) / dilation (> 0) in pixels -> count
	int compared = 0;
	for (int k = 0; k < 80; ++k)
	{
		std::mt19937_64 truthRng(1), rng(900 + k);
		const CameraFrame truth = cam.renderTruth(lookingAlongRow(), truthRng);
		const CameraFrame f = cam.render(lookingAlongRow(), rng);
		for (const auto& d : f.detections)
		{
			REQUIRE(d.landmark >= 0);
			const auto t = std::find_if(truth.detections.begin(), truth.detections.end(), [&](const Detection& x) {
				return x.landmark == d.landmark;
			});
			REQUIRE(t != truth.detections.end());
			// Only masks clear of the image border and wide enough to survive a 2 px erosion.
			if (t->box.x < 3 || t->box.x + t->box.width > cp.width - 3 || t->box.y < 3 ||
				t->box.y + t->box.height > cp.height - 3 || t->box.width < 8)
				continue;
			const int morph = (d.box.width - t->box.width) / 2;
			REQUIRE(std::abs(morph) <= 2);
			// The mask is exactly the true mask eroded/dilated by a (2|k|+1)^2 square.
			cv::Mat full = cv::Mat::zeros(cp.height, cp.width, CV_8U), expected;
			full(t->box).setTo(255, t->mask);
			if (morph == 0)
				expected = full;
			else
			{
				const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * std::abs(morph) + 1, 2 * std::abs(morph) + 1));
				if (morph > 0) cv::dilate(full, expected, kernel);
				else
					cv::erode(full, expected, kernel);
			}
			cv::Mat got = cv::Mat::zeros(cp.height, cp.width, CV_8U);
			got(d.box).setTo(255, d.mask);
			CHECK(cv::countNonZero(got != expected) == 0);
			++byK[morph];
			++compared;
		}
	}
	REQUIRE(compared > 200);
	for (int m = -2; m <= 2; ++m)
	{
		INFO("morph " << m);
		CHECK(static_cast<double>(byK[m]) / compared == Approx(0.2).margin(0.06));
	}
}

TEST_CASE("CameraSim: a yawed, offset mount renders where MRPT and the front-end put it", "[sim]")
{
	// The camera looks 30 deg to the left of the robot's heading, mounted off-centre.
	CameraParams cp = exactCamera();
	cp.yawDeg = 30;
	cp.x = 0.2;
	cp.y = 0.15;
	const double mountYaw = cp.yawDeg * M_PI / 180;
	for (const auto& [along, left] : {std::pair{3.0, 0.3}, std::pair{4.5, -0.6}})
	{
		// The trunk `along` m along the camera's optical axis, `left` m to its left.
		TruthSample pose;
		pose.x = -1;
		pose.y = 0.5;
		pose.yaw = -0.4;
		const double h = pose.yaw + mountYaw;
		const double camX = pose.x + std::cos(pose.yaw) * cp.x - std::sin(pose.yaw) * cp.y;
		const double camY = pose.y + std::sin(pose.yaw) * cp.x + std::cos(pose.yaw) * cp.y;
		const double tx = camX + std::cos(h) * along - std::sin(h) * left;
		const double ty = camY + std::sin(h) * along + std::cos(h) * left;
		WorldParams wp;
		wp.trunkDiameterMin = wp.trunkDiameterMax = 0.07;
		std::mt19937_64 wrng(1);
		const World w = buildWorld(test::siteWithLandmarks({{tx, ty}}), wp, wrng);
		const CameraSim cam(w, cp);
		std::mt19937_64 rng(2);
		const auto obs = cam.toObservation(cam.render(pose, rng), mrpt::Clock::fromDouble(1e9));
		INFO("trunk " << along << " m ahead of the camera, " << left << " m left");
		CHECK(obs->sensorPose.yaw() == Approx(mountYaw));
		CHECK(obs->sensorPose.y() == Approx(cp.y));
		// MRPT's unprojection into the robot frame, then the world: the trunk's surface.
		mrpt::maps::CSimplePointsMap pts;
		mrpt::obs::T3DPointsProjectionParams pp;
		pp.takeIntoAccountSensorPoseOnRobot = true;
		obs->unprojectInto(pts, pp);
		int onTrunk = 0;
		for (std::size_t i = 0; i < pts.size(); ++i)
		{
			float x, y, z;
			pts.getPoint(i, x, y, z);
			if (z < 0.05) continue;	 // ground
			const double wx = pose.x + std::cos(pose.yaw) * x - std::sin(pose.yaw) * y;
			const double wy = pose.y + std::sin(pose.yaw) * x + std::cos(pose.yaw) * y;
			CHECK(std::abs(std::hypot(wx - tx, wy - ty) - 0.035) < 0.01);
			++onTrunk;
		}
		CHECK(onTrunk > 100);
		// The front-end's BEV projection (min depth under the mask, pinhole, extrinsic) + radius.
		spf::frontend::TCameraProjectorOptions opts;
		opts.surfaceToCentre = 0.035;
		const auto lms = spf::frontend::CameraLandmarkProjector(opts).project(
			spf::frontend::cameraFrameFrom(*obs), spf::frontend::masksFromPixelLabels(*obs, std::nullopt));
		REQUIRE(lms.size() == 1);
		const double wx = pose.x + std::cos(pose.yaw) * lms[0].x - std::sin(pose.yaw) * lms[0].y;
		const double wy = pose.y + std::sin(pose.yaw) * lms[0].x + std::cos(pose.yaw) * lms[0].y;
		CHECK(std::hypot(wx - tx, wy - ty) < 0.02);
	}
}

TEST_CASE("CameraSim: depth noise grows with the square of the depth", "[sim]")
{
	// Trunks at 2 m and 5 m straight ahead, left and right of the optical axis.
	WorldParams wp;
	wp.trunkDiameterMin = wp.trunkDiameterMax = 0.1;
	std::mt19937_64 wrng(1);
	const World w = buildWorld(test::siteWithLandmarks({{2.0, 0.3}, {5.0, -0.5}}), wp, wrng);
	CameraParams exact = exactCamera(), noisy = exactCamera();
	exact.x = noisy.x = exact.y = noisy.y = 0;
	exact.ground = noisy.ground = false;
	noisy.depthNoiseAt1m = 0.004;
	const CameraSim a(w, exact), b(w, noisy);
	std::map<int, std::pair<double, int>> byTrunk;	// landmark -> (sum of squared errors, n)
	for (int k = 0; k < 300; ++k)
	{
		std::mt19937_64 ra(k), rb(k);
		const CameraFrame fa = a.renderTruth(TruthSample{}, ra), fb = b.renderTruth(TruthSample{}, rb);
		for (int r = 0; r < fa.depth.rows; r += 8)
			for (int c = 0; c < fa.depth.cols; ++c)
			{
				const int id = fa.cylinderIds.at<std::int32_t>(r, c) - 1;
				if (id < 0 || fa.depth.at<std::uint16_t>(r, c) == 0) continue;
				// One noise draw per column and cylinder: sample each column once.
				if (r > 0 && fa.cylinderIds.at<std::int32_t>(r - 8, c) == id + 1) continue;
				const double e = 0.001 * (fb.depth.at<std::uint16_t>(r, c) - fa.depth.at<std::uint16_t>(r, c));
				auto& [s2, n] = byTrunk[w.cylinders[id].landmark];
				s2 += e * e;
				++n;
			}
	}
	REQUIRE(byTrunk.size() == 2);
	const double near = std::sqrt(byTrunk[0].first / byTrunk[0].second);
	const double far = std::sqrt(byTrunk[1].first / byTrunk[1].second);
	INFO("sigma at 2 m " << near << ", at 5 m " << far << " (n " << byTrunk[0].second << ", " << byTrunk[1].second << ")");
	CHECK(near == Approx(0.004 * 4).epsilon(0.1));	 // (millimetre rounding: 0.3 mm rms, negligible)
	CHECK(far == Approx(0.004 * 25).epsilon(0.1));
}
