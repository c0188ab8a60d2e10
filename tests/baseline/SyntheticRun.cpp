#include "SyntheticRun.h"

#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/serialization/CArchive.h>

#include <array>
#include <cmath>
#include <limits>

#include "libspf/obs/GpsFix.h"

namespace spf::test
{
namespace
{
using Seg = std::array<double, 4>;

std::vector<Seg> world()
{
	std::vector<Seg> s{{0, 0, 20, 0}, {20, 0, 20, 10}, {20, 10, 0, 10}, {0, 10, 0, 0}};
	// Pillars (0.4 m boxes) at asymmetric places, and an inner wall.
	for (auto [cx, cy] : std::vector<std::array<double, 2>>{{4, 5}, {9, 2}, {13, 8}, {16, 4.5}, {6.5, 8.5}})
	{
		const double h = 0.2;
		s.push_back({cx - h, cy - h, cx + h, cy - h});
		s.push_back({cx + h, cy - h, cx + h, cy + h});
		s.push_back({cx + h, cy + h, cx - h, cy + h});
		s.push_back({cx - h, cy + h, cx - h, cy - h});
	}
	s.push_back({10, 4, 10, 6});
	return s;
}

double castRay(const std::vector<Seg>& segs, double ox, double oy, double a, double maxRange)
{
	const double dx = std::cos(a), dy = std::sin(a);
	double best = std::numeric_limits<double>::infinity();
	for (const auto& s : segs)
	{
		const double ex = s[2] - s[0], ey = s[3] - s[1];
		const double den = dx * ey - dy * ex;
		if (std::abs(den) < 1e-12) continue;
		const double wx = s[0] - ox, wy = s[1] - oy;
		const double t = (wx * ey - wy * ex) / den;	 // along the ray
		const double u = (wx * dy - wy * dx) / den;	 // along the segment
		if (t > 1e-9 && u >= 0 && u <= 1) best = std::min(best, t);
	}
	return best <= maxRange ? best : -1;
}
}  // namespace

SyntheticRun writeSyntheticRun(const std::string& prefix, double gpsOffsetX, double gpsOffsetY)
{
	SyntheticRun run;
	run.rawlog = prefix + ".rawlog";
	run.gtTum = prefix + "_gt.tum";
	const auto segs = world();

	// A rounded-rectangle loop: y = 2.5 eastwards, x = 18 north, y = 7.5 westwards, 0.1 m steps.
	std::vector<std::array<double, 3>> path;
	auto straight = [&](double x0, double y0, double x1, double y1) {
		const double len = std::hypot(x1 - x0, y1 - y0);
		const int n = static_cast<int>(std::round(len / 0.1));
		for (int i = 0; i < n; ++i)
			path.push_back({x0 + (x1 - x0) * i / n, y0 + (y1 - y0) * i / n, std::atan2(y1 - y0, x1 - x0)});
	};
	straight(2, 2.5, 18, 2.5);
	straight(18, 2.5, 18, 7.5);
	straight(18, 7.5, 2, 7.5);

	mrpt::io::CFileGZOutputStream out(run.rawlog);
	auto arch = mrpt::serialization::archiveFrom(out);
	const double t0 = 1.0e9, rate = 5.0;
	for (std::size_t i = 0; i < path.size(); ++i)
	{
		const auto [x, y, yaw] = path[i];
		const double t = t0 + static_cast<double>(i) / rate;
		const auto stamp = mrpt::Clock::fromDouble(t);
		run.gt.push_back(TumPose::planar(t, x, y, yaw));

		mrpt::obs::CObservation2DRangeScan scan;
		scan.sensorLabel = "LIDAR";
		scan.timestamp = stamp;
		scan.aperture = static_cast<float>(2 * M_PI);
		scan.rightToLeft = true;
		scan.maxRange = 20.0f;
		const int beams = 360;
		scan.resizeScan(beams);
		for (int b = 0; b < beams; ++b)
		{
			// MRPT spreads the beams over [-aperture/2, +aperture/2] inclusive.
			const double rel = -M_PI + 2 * M_PI * b / (beams - 1);
			const double r = castRay(segs, x, y, yaw + rel, 20.0);
			scan.setScanRange(b, r > 0 ? static_cast<float>(r) : 20.0f);
			scan.setScanRangeValidity(b, r > 0);
		}
		arch << scan;

		mrpt::obs::CObservationOdometry odo;
		odo.sensorLabel = "ODOMETRY";
		odo.timestamp = stamp;
		// Odometry in its own frame: the GT shifted and rotated by a fixed transform.
		const mrpt::poses::CPose2D odoOrigin(-3.0, 7.0, 0.4);
		odo.odometry = odoOrigin + mrpt::poses::CPose2D(x, y, yaw);
		arch << odo;

		if (i % 2 == 0)	 // GPS at half the frame rate
		{
			GpsFix fix;
			fix.timestamp = stamp;
			fix.position = run.origin.toGeodetic({x + gpsOffsetX, y + gpsOffsetY, 0.0});
			fix.sigma_m = run.gpsSigma;
			arch << *makeGpsObservation(fix);
			run.gpsLocal.push_back(TumPose::planar(t, x + gpsOffsetX, y + gpsOffsetY, yaw));
		}
	}
	writeTum(run.gtTum, run.gt);
	return run;
}
}  // namespace spf::test
