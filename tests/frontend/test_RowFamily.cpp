#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "libspf/core/Error.h"
#include "libspf/frontend/LidarLandmarkDetector.h"
#include "libspf/frontend/RowFamily.h"
#include "libspf/frontend/SyntheticScan.h"

using namespace spf;
using namespace spf::frontend;

namespace
{
std::vector<Point2> returnsWithin(const PlanarScan& scan, double maxRange)
{
	std::vector<Point2> pts;
	for (std::size_t i = 0; i < scan.size(); ++i)
		if (scan.valid[i] && scan.ranges[i] <= maxRange)
			pts.push_back({scan.ranges[i] * std::cos(double(scan.angles[i])), scan.ranges[i] * std::sin(double(scan.angles[i]))});
	return pts;
}

// The scene turned by `yaw` about the sensor (the robot not aligned with the rows).
SyntheticScanSpec turned(SyntheticScanSpec spec, double yaw)
{
	const double c = std::cos(yaw), s = std::sin(yaw);
	auto rot = [&](double& x, double& y) {
		const double nx = c * x - s * y;
		y = s * x + c * y;
		x = nx;
	};
	for (auto& k : spec.circles) rot(k.x, k.y);
	for (auto& g : spec.segments) rot(g.x0, g.y0), rot(g.x1, g.y1);
	return spec;
}
}  // namespace

TEST_CASE("Row family: direction and phase of the rows from all returns of a scan", "[frontend]")
{
	for (const double yawDeg : {0.0, 17.0, -35.0})
	{
		const double yaw = yawDeg * M_PI / 180;
		const auto spec = turned(vineyardScene(7, 1.25, 1.4, 4, 0), yaw);
		const RowFamily rows = fitRowFamily(returnsWithin(renderSyntheticScan(spec), 4.0), 2.5, 0.2);
		INFO("yaw " << yawDeg << " deg: normal " << rows.nx << " " << rows.ny << " support " << rows.support);
		// The rows run along the turned x axis: the normal is the turned y axis (either sign).
		CHECK(std::abs(-std::sin(yaw) * rows.nx + std::cos(yaw) * rows.ny) > std::cos(2 * M_PI / 180));
		CHECK(rows.support > 1.5 * rows.rivalSupport);
		for (const auto& c : spec.circles)
			if (std::hypot(c.x, c.y) < 3.8) CHECK(rows.offset(c.x, c.y) < 0.1);
		// The middle of the corridor is half a spacing off.
		CHECK(rows.offset(2 * std::cos(yaw), 2 * std::sin(yaw)) == Approx(1.25).margin(0.1));
	}
	CHECK(fitRowFamily({}, 2.5, 0.2).support == 0);
}

TEST_CASE("Row filter: a trunk-like object in the corridor is dropped, the row trunks are kept", "[frontend]")
{
	auto spec = vineyardScene(11, 1.25, 1.4, 4, 0);
	spec.rangeNoise = 0.005;
	spec.circles.push_back({2.0, 0.15, 0.03, LandmarkClass::Trunk});  // a stake or a thick weed mid-corridor
	const PlanarScan scan = renderSyntheticScan(spec);
	auto near = [](const std::vector<BevLandmark>& det, double x, double y) {
		for (const auto& d : det)
			if (std::hypot(d.x - x, d.y - y) < 0.1) return true;
		return false;
	};
	TLidarLandmarkDetectorOptions off;
	off.rowSpacing = 0;
	TLidarLandmarkDetectorOptions on;
	on.rowSpacing = 2.5;
	LidarDetectionStats stats;
	const auto without = LidarLandmarkDetector(off).detectInSensorFrame(scan);
	const auto with = LidarLandmarkDetector(on).detectInSensorFrame(scan, &stats);
	CHECK(near(without, 2.0, 0.15));
	CHECK_FALSE(near(with, 2.0, 0.15));
	CHECK(stats.offRow >= 1);
	int rowTrunks = 0, kept = 0;
	for (const auto& c : spec.circles)
		if (std::abs(std::abs(c.y) - 1.25) < 0.03 && near(without, c.x, c.y))
			++rowTrunks, kept += near(with, c.x, c.y);
	CHECK(rowTrunks >= 4);
	CHECK(kept == rowTrunks);

	// No rows in view (small objects scattered all around, as in an open headland): no direction
	// stands out and the filter keeps everything.
	SyntheticScanSpec open;
	open.rangeNoise = 0.005;
	std::mt19937 rng(5);
	std::uniform_real_distribution<double> u(-3.5, 3.5);
	while (open.circles.size() < 40)
	{
		const double x = u(rng), y = u(rng);
		if (std::hypot(x, y) > 0.8 && std::hypot(x, y) < 3.8) open.circles.push_back({x, y, 0.03, LandmarkClass::Trunk});
	}
	LidarDetectionStats openStats;
	const auto openDet = LidarLandmarkDetector(on).detectInSensorFrame(renderSyntheticScan(open), &openStats);
	CHECK(openStats.offRow == 0);
	CHECK(openDet.size() == LidarLandmarkDetector(off).detectInSensorFrame(renderSyntheticScan(open)).size());
}

TEST_CASE("Row spacing of a map: the median distance between neighbouring rows", "[frontend]")
{
	MapGeometry map;
	const double dir = 0.6, ux = std::cos(dir), uy = std::sin(dir), nx = -uy, ny = ux;
	const double offsets[] = {0.0, 2.4, 4.9, 7.5};	// gaps 2.4, 2.5, 2.6
	for (int r = 0; r < 4; ++r)
		for (int k = 0; k < 6; ++k)
		{
			Landmark l;
			l.row = r;
			const double along = 1.4 * k + 0.3 * r;
			l.x = offsets[r] * nx + along * ux;
			l.y = offsets[r] * ny + along * uy;
			map.landmarks.push_back(l);
		}
	CHECK(mapRowSpacing(map) == Approx(2.5).margin(1e-9));
	TLidarLandmarkDetectorOptions o;
	o.resolveRowSpacing(map);
	CHECK(o.rowSpacing == Approx(2.5).margin(1e-9));
	TLidarLandmarkDetectorOptions off;
	off.rowSpacing = 0;
	off.resolveRowSpacing(map);
	CHECK(off.rowSpacing == 0);
	MapGeometry oneRow;
	oneRow.landmarks = {map.landmarks.begin(), map.landmarks.begin() + 6};
	CHECK(mapRowSpacing(oneRow) == 0);
}

TEST_CASE("Row filter options: bad values are errors", "[frontend]")
{
	TLidarLandmarkDetectorOptions o;
	o.rowSpacing = -2;
	CHECK_THROWS_AS(o.validate(), spf::Error);
	o.rowSpacing = 2.5;
	o.rowTolerance = 1.3;
	CHECK_THROWS_AS(o.validate(), spf::Error);
	o.rowTolerance = 0;
	CHECK_THROWS_AS(o.validate(), spf::Error);
	o.rowTolerance = 0.2;
	CHECK_NOTHROW(o.validate());
}
