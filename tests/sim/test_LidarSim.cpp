#include <catch2/catch.hpp>

#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/poses/CPose3D.h>

#include <cmath>
#include <random>
#include <tuple>

#include "SimTestWorlds.h"
#include "libspf/sim/LidarSim.h"
#include "libspf/sim/World.h"

using namespace spf::sim;

namespace
{
World worldOf(const Site& site, double trunkDiameter)
{
	WorldParams wp;
	wp.trunkDiameterMin = wp.trunkDiameterMax = trunkDiameter;
	std::mt19937_64 rng(1);
	return buildWorld(site, wp, rng);
}
}  // namespace

TEST_CASE("LidarSim: a beam towards a known trunk returns the range to its surface", "[sim]")
{
	// Trunk 4 m ahead and 1 m to the left of a robot at (1, 2) heading 30 deg.
	const double yaw = M_PI / 6;
	const double fx = 4.0, fy = 1.0;
	const double tx = 1 + std::cos(yaw) * fx - std::sin(yaw) * fy, ty = 2 + std::sin(yaw) * fx + std::cos(yaw) * fy;
	const World w = worldOf(test::siteWithLandmarks({{tx, ty}}), 0.08);
	LidarParams lp;
	lp.rangeSigma = 0;
	lp.dropout = 0;
	lp.x = 0.2;	 // mounted 20 cm forward of the base
	const LidarSim lidar(w, lp);
	TruthSample pose;
	pose.x = 1;
	pose.y = 2;
	pose.yaw = yaw;
	// The beam nearest to the trunk's bearing from the sensor.
	const double bearing = std::atan2(fy, fx - lp.x);
	int best = 0;
	for (int i = 0; i < lp.beams; ++i)
		if (std::abs(lidar.beamAngles()[i] - bearing) < std::abs(lidar.beamAngles()[best] - bearing)) best = i;
	const double beamErr = lidar.beamAngles()[best] - bearing;
	// Exact expected range along that beam: entry into the 4 cm-radius circle.
	const double d = std::hypot(fx - lp.x, fy);
	const double off = d * std::sin(beamErr);
	const double expected = d * std::cos(beamErr) - std::sqrt(0.04 * 0.04 - off * off);
	std::mt19937_64 rng(3);
	const LidarScan scan = lidar.scan(pose, rng);
	REQUIRE(scan.valid[best]);
	CHECK(scan.ranges[best] == Approx(expected).margin(1e-5));
	CHECK(std::abs(scan.ranges[best] - (d - 0.04)) < 0.002);
	// Every other beam sees nothing: no return, flagged invalid at max range.
	int valid = 0;
	for (int i = 0; i < lp.beams; ++i) valid += scan.valid[i];
	CHECK(valid >= 1);
	CHECK(valid <= 4);	// an 8 cm trunk at 4.1 m subtends 3.4 beam spacings (0.0058 rad)
	for (int i = 0; i < lp.beams; ++i)
		if (!scan.valid[i]) CHECK(scan.ranges[i] == Approx(lp.maxRange));
	// In the dataset layout no return is max range + 1, like the real recordings' 51.0.
	const auto csv = lidar.toCsvScan(scan);
	CHECK(csv.ranges[(best + 500) % lp.beams] == Approx(51.0));
	CHECK(csv.angle(best) == Approx(lidar.beamAngles()[best]).margin(1e-12));

	// The MRPT observation carries the same ranges, beam angles and mounting.
	const auto obs = lidar.toObservation(scan, mrpt::Clock::fromDouble(1e9));
	CHECK(obs->getScanSize() == 1083u);
	CHECK(obs->sensorLabel == "LIDAR");
	CHECK(obs->getScanAngle(best) == Approx(lidar.beamAngles()[best]).margin(1e-5));
	CHECK(obs->getScanRange(best) == Approx(expected).margin(1e-5));
	CHECK(obs->sensorPose.x() == Approx(0.2));
	CHECK(std::abs(obs->sensorPose.yaw()) < 1e-9);  // beams centred on the sensor's x axis
	CHECK_FALSE(obs->getScanRangeValidity((best + 500) % lp.beams));
}

TEST_CASE("LidarSim: range noise and dropouts follow their configuration", "[sim]")
{
	// A ring of trunks around the robot so that every beam has a target.
	std::vector<std::pair<double, double>> ring;
	for (int k = 0; k < 720; ++k) ring.emplace_back(3 * std::cos(k * M_PI / 360), 3 * std::sin(k * M_PI / 360));
	const World w = worldOf(test::siteWithLandmarks(ring), 0.03);
	LidarParams exact;
	exact.rangeSigma = 0;
	exact.dropout = 0;
	LidarParams noisy;
	noisy.rangeSigma = 0.02;
	noisy.dropout = 0.1;
	const LidarSim a(w, exact), b(w, noisy);
	TruthSample pose;
	double sum2 = 0;
	long n = 0, dropped = 0, total = 0;
	for (int f = 0; f < 20; ++f)
	{
		std::mt19937_64 ra(f), rb(f);
		const LidarScan sa = a.scan(pose, ra), sb = b.scan(pose, rb);
		for (std::size_t i = 0; i < sa.ranges.size(); ++i)
		{
			if (!sa.valid[i]) continue;
			++total;
			if (!sb.valid[i])
			{
				++dropped;
				continue;
			}
			const double e = sb.ranges[i] - sa.ranges[i];
			sum2 += e * e;
			++n;
		}
	}
	REQUIRE(total > 15000);
	CHECK(std::sqrt(sum2 / n) == Approx(0.02).epsilon(0.05));
	CHECK(static_cast<double>(dropped) / total == Approx(0.1).margin(0.01));
}

TEST_CASE("LidarSim: clutter in the scan plane blocks the beam, clutter below or above it does not", "[sim]")
{
	// The middle beam of a sensor at the origin looks along +x (scan height 0.3 m).
	// A trunk 5 m ahead; in front of it, per case, a weed or foliage cylinder at 2 m.
	struct Case
	{
		const char* what;
		CylinderKind kind;
		double z0, z1;
		bool blocks;
	};
	for (const Case& k : {Case{"short grass", CylinderKind::Weed, 0.0, 0.2, false},
						  Case{"tall weed", CylinderKind::Weed, 0.0, 0.5, true},
						  Case{"foliage at scan height", CylinderKind::Foliage, 0.15, 1.6, true},
						  Case{"foliage above the scan", CylinderKind::Foliage, 0.5, 1.6, false},
						  Case{"headland object", CylinderKind::HeadlandObject, 0.0, 1.0, true}})
	{
		INFO(k.what);
		World w = worldOf(test::siteWithLandmarks({{5.0, 0.0}}), 0.06);
		Cylinder c;
		c.x = 2.0;
		c.y = 0.0;
		c.r = 0.01;
		c.z0 = k.z0;
		c.z1 = k.z1;
		c.kind = k.kind;
		w.cylinders.push_back(c);
		LidarParams lp;
		lp.rangeSigma = 0;
		lp.dropout = 0;
		lp.beams = 361;  // odd: the middle beam points along +x
		const LidarSim lidar(w, lp);
		const int ahead = 180;	// beams are centred on +x: beam 180 of 361 is at angle 0
		REQUIRE(std::abs(lidar.beamAngles()[ahead]) < 1e-12);
		std::mt19937_64 rng(1);
		const LidarScan scan = lidar.scan(TruthSample{}, rng);
		REQUIRE(scan.valid[ahead]);
		CHECK(scan.ranges[ahead] == Approx(k.blocks ? 1.99 : 4.97).margin(1e-6));
	}
}

TEST_CASE("LidarSim: targets beyond max range or nearer than min range give no return", "[sim]")
{
	for (const auto& [x, maxRange, expectValid] :
		 {std::tuple{8.0, 10.0, true}, std::tuple{12.0, 10.0, false}, std::tuple{0.25, 10.0, false}})
	{
		INFO("trunk at " << x << " m, max range " << maxRange);
		const World w = worldOf(test::siteWithLandmarks({{x, 0.0}}), 0.06);
		LidarParams lp;
		lp.rangeSigma = 0;
		lp.dropout = 0;
		lp.beams = 361;  // odd: the middle beam points along +x
		lp.maxRange = maxRange;
		lp.minRange = 0.3;
		const LidarSim lidar(w, lp);
		std::mt19937_64 rng(1);
		const LidarScan scan = lidar.scan(TruthSample{}, rng);
		CHECK(static_cast<bool>(scan.valid[180]) == expectValid);
		if (expectValid) CHECK(scan.ranges[180] == Approx(x - 0.03).margin(1e-6));
		// The dataset layout's "no return" is max range + 1.
		if (!expectValid) CHECK(lidar.toCsvScan(scan).ranges[180] == Approx(maxRange + 1));
	}
}

TEST_CASE("LidarSim: with a yawed, offset mount MRPT's own projection of the scan lands on the trunks", "[sim]")
{
	std::vector<std::pair<double, double>> trunks{{3.0, 1.0}, {-2.0, 2.5}, {0.5, -4.0}, {6.0, -1.0}};
	const World w = worldOf(test::siteWithLandmarks(trunks), 0.08);
	LidarParams lp;
	lp.rangeSigma = 0;
	lp.dropout = 0;
	lp.x = 0.25;
	lp.y = -0.1;
	lp.yawDeg = 90;	 // mounted sideways
	const LidarSim lidar(w, lp);
	TruthSample pose;
	pose.x = 0.3;
	pose.y = -0.2;
	pose.yaw = 0.7;
	std::mt19937_64 rng(1);
	const auto obs = lidar.toObservation(lidar.scan(pose, rng), mrpt::Clock::fromDouble(1e9));
	mrpt::maps::CSimplePointsMap pts;
	const mrpt::poses::CPose3D robot(pose.x, pose.y, 0, pose.yaw, 0, 0);
	pts.insertObservation(*obs, robot);
	std::vector<int> hitsPerTrunk(trunks.size(), 0);
	REQUIRE(pts.size() > 4);
	for (std::size_t i = 0; i < pts.size(); ++i)
	{
		float x, y, z;
		pts.getPoint(i, x, y, z);
		std::size_t best = 0;
		for (std::size_t k = 1; k < trunks.size(); ++k)
			if (std::hypot(x - trunks[k].first, y - trunks[k].second) < std::hypot(x - trunks[best].first, y - trunks[best].second))
				best = k;
		CHECK(std::abs(std::hypot(x - trunks[best].first, y - trunks[best].second) - 0.04) < 1e-4);
		++hitsPerTrunk[best];
	}
	for (int n : hitsPerTrunk) CHECK(n >= 1);
}

TEST_CASE("LidarSim: an undeclared mount casts from the mount but the recording states the base origin", "[sim]")
{
	const World w = worldOf(test::siteWithLandmarks({{3.0, 0.0}}), 0.08);	// 3 m ahead
	LidarParams lp;
	lp.rangeSigma = 0;
	lp.dropout = 0;
	lp.x = 0.1;
	lp.mountKnown = false;
	const LidarSim lidar(w, lp);
	TruthSample pose;
	std::mt19937_64 rng(1);
	const LidarScan scan = lidar.scan(pose, rng);
	const int ahead = int(lidar.beamAngles().size() / 2);  // the beam along +x
	REQUIRE(scan.valid[ahead]);
	CHECK(scan.ranges[ahead] == Approx(3.0 - 0.1 - 0.04).margin(1e-4));	 // from the true mount
	const auto obs = lidar.toObservation(scan, mrpt::Clock::fromDouble(1e9));
	CHECK(obs->sensorPose.x() == 0);  // what the recording claims
	CHECK(obs->sensorPose.y() == 0);
	CHECK(obs->sensorPose.z() == 0);
	lp.mountKnown = true;
	CHECK(LidarSim(w, lp).toObservation(scan, mrpt::Clock::fromDouble(1e9))->sensorPose.x() == Approx(0.1));
}
