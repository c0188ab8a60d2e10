#include "libspf/frontend/LidarLandmarkDetector.h"

#include <mrpt/config/CConfigFileBase.h>

#include <algorithm>
#include <cmath>
#include <ostream>

#include "libspf/core/Error.h"
#include "libspf/core/YamlSection.h"
#include "libspf/frontend/CircleFit.h"

namespace spf::frontend
{
void TLidarLandmarkDetectorOptions::loadFromConfigFile(
	const mrpt::config::CConfigFileBase& c, const std::string& s)
{
	minRange = readNumber(c, s, "min_range", minRange);
	maxRange = readNumber(c, s, "max_range", maxRange);
	breakpointLambdaDeg = readNumber(c, s, "breakpoint_lambda_deg", breakpointLambdaDeg);
	breakpointSigma = readNumber(c, s, "breakpoint_sigma", breakpointSigma);
	maxGapBeams = readInteger(c, s, "max_gap_beams", maxGapBeams);
	minPoints = readInteger(c, s, "min_points", minPoints);
	maxDiameter = readNumber(c, s, "max_diameter", maxDiameter);
	pointCountSlack = readNumber(c, s, "point_count_slack", pointCountSlack);
	isolationMargin = readNumber(c, s, "isolation_margin", isolationMargin);
	isolationWidth = readNumber(c, s, "isolation_width", isolationWidth);
	isolationMinBeams = readInteger(c, s, "isolation_min_beams", isolationMinBeams);
	mergeDistance = readNumber(c, s, "merge_distance", mergeDistance);
	defaultRadius = readNumber(c, s, "default_radius", defaultRadius);
	classifyByDiameter = readBoolean(c, s, "classify_by_diameter", classifyByDiameter);
	poleMinDiameter = readNumber(c, s, "pole_min_diameter", poleMinDiameter);
	validate();
}

void TLidarLandmarkDetectorOptions::dumpToTextStream(std::ostream& o) const
{
	o << "minRange=" << minRange << " maxRange=" << maxRange << " breakpointLambdaDeg="
	  << breakpointLambdaDeg << " breakpointSigma=" << breakpointSigma << " maxGapBeams=" << maxGapBeams
	  << " minPoints=" << minPoints << " maxDiameter=" << maxDiameter << " pointCountSlack="
	  << pointCountSlack << " isolationMargin=" << isolationMargin << " isolationWidth=" << isolationWidth
	  << " isolationMinBeams=" << isolationMinBeams << " mergeDistance=" << mergeDistance
	  << " defaultRadius=" << defaultRadius << " classifyByDiameter=" << classifyByDiameter
	  << " poleMinDiameter=" << poleMinDiameter << "\n";
}

void TLidarLandmarkDetectorOptions::validate() const
{
	auto need = [](bool ok, const char* what) {
		if (!ok) throw Error(std::string("LiDAR landmark detector options: ") + what);
	};
	need(minRange >= 0 && maxRange > minRange, "need 0 <= min_range < max_range");
	need(breakpointLambdaDeg > 0 && breakpointLambdaDeg < 90, "breakpoint_lambda_deg must be in (0, 90)");
	need(breakpointSigma >= 0, "breakpoint_sigma must be >= 0");
	need(maxGapBeams >= 0, "max_gap_beams must be >= 0");
	need(minPoints >= 1, "min_points must be >= 1");
	need(maxDiameter > 0, "max_diameter must be > 0");
	need(pointCountSlack >= 0, "point_count_slack must be >= 0");
	need(isolationMargin >= 0 && isolationWidth >= 0 && isolationMinBeams >= 0,
		"isolation parameters must be >= 0");
	need(mergeDistance >= 0, "merge_distance must be >= 0");
	need(defaultRadius > 0, "default_radius must be > 0");
	need(poleMinDiameter > 0, "pole_min_diameter must be > 0");
}

LidarLandmarkDetector::LidarLandmarkDetector(TLidarLandmarkDetectorOptions opts) : m_opts(std::move(opts))
{
	m_opts.validate();
}

namespace
{
// Largest fixed-radius fit residual still accepted as "a round thing" [m].
constexpr double kMaxFixedFitRms = 0.03;

// Merges detections closer than `dist` (point-count weighted centre; the class survives only
// if all merged parts agree). Quadratic, but a scan yields a few dozen detections.
void mergeClose(std::vector<BevLandmark>& lms, double dist, int& merged)
{
	if (dist <= 0) return;
	for (bool again = true; again;)
	{
		again = false;
		for (std::size_t i = 0; i < lms.size() && !again; ++i)
			for (std::size_t j = i + 1; j < lms.size() && !again; ++j)
			{
				if (std::hypot(lms[i].x - lms[j].x, lms[i].y - lms[j].y) > dist) continue;
				BevLandmark& a = lms[i];
				const BevLandmark& b = lms[j];
				const double wa = a.numPoints, wb = b.numPoints, w = std::max(1.0, wa + wb);
				a.x = (wa * a.x + wb * b.x) / w;
				a.y = (wa * a.y + wb * b.y) / w;
				if (a.cls != b.cls) a.cls.reset();
				a.radius = std::max(a.radius, b.radius);
				a.numPoints += b.numPoints;
				lms.erase(lms.begin() + long(j));
				++merged;
				again = true;
			}
	}
}

struct Cluster
{
	std::vector<std::size_t> beams;	 // scan indices, in scan order
};
}  // namespace

std::vector<BevLandmark> LidarLandmarkDetector::detectInSensorFrame(
	const PlanarScan& scan, LidarDetectionStats* statsOut) const
{
	scan.validate("LiDAR scan");
	LidarDetectionStats stats;
	std::vector<BevLandmark> out;
	const std::size_t n = scan.size();
	if (n < 2)
	{
		if (statsOut) *statsOut = stats;
		return out;
	}
	const double dphi = std::abs(scan.angularStep());
	const bool wrap = scan.wrapsAround;
	auto usable = [&](std::size_t i) {
		return scan.valid[i] && scan.ranges[i] >= m_opts.minRange && scan.ranges[i] <= m_opts.maxRange;
	};
	auto point = [&](std::size_t i) {
		return Point2{scan.ranges[i] * std::cos(double(scan.angles[i])),
			scan.ranges[i] * std::sin(double(scan.angles[i]))};
	};
	const double lambda = m_opts.breakpointLambdaDeg * M_PI / 180.0;
	auto joined = [&](std::size_t a, std::size_t b, std::size_t steps) {
		const double dth = dphi * steps;
		if (dth >= lambda) return false;
		const double dmax = scan.ranges[a] * std::sin(dth) / std::sin(lambda - dth) + 3 * m_opts.breakpointSigma;
		const Point2 pa = point(a), pb = point(b);
		return std::hypot(pa.x - pb.x, pa.y - pb.y) <= dmax;
	};

	// Order of traversal: for a full-circle scan start right after a break so that no
	// cluster is split across the seam.
	std::vector<std::size_t> order;
	order.reserve(n);
	std::size_t start = 0;
	if (wrap)
	{
		for (std::size_t i = 0; i < n; ++i)
			if (!usable(i))
			{
				start = (i + 1) % n;
				break;
			}
	}
	for (std::size_t k = 0; k < n; ++k) order.push_back((start + k) % n);

	std::vector<Cluster> clusters;
	Cluster cur;
	std::size_t lastPos = 0;  // position in `order` of the last usable beam of `cur`
	for (std::size_t pos = 0; pos < n; ++pos)
	{
		const std::size_t i = order[pos];
		if (!usable(i)) continue;
		if (!cur.beams.empty())
		{
			const std::size_t steps = pos - lastPos;
			if (steps - 1 > std::size_t(m_opts.maxGapBeams) || !joined(cur.beams.back(), i, steps))
			{
				clusters.push_back(std::move(cur));
				cur = Cluster{};
			}
		}
		cur.beams.push_back(i);
		lastPos = pos;
	}
	if (!cur.beams.empty()) clusters.push_back(std::move(cur));
	stats.clusters = int(clusters.size());

	// Is beam j (raw, any range) evidence against isolation of a cluster at range rmin?
	auto blocks = [&](long j, double rmin) {
		if (j < 0 || j >= long(n))
		{
			if (!wrap) return true;	 // beyond the field of view: cannot tell, reject
			j = (j % long(n) + long(n)) % long(n);
		}
		const auto jj = std::size_t(j);
		if (!scan.valid[jj] || !std::isfinite(scan.ranges[jj])) return false;
		const double r = scan.ranges[jj];
		if (r < m_opts.minRange) return false;	// body/noise returns are not occluders
		return r < rmin + m_opts.isolationMargin;
	};

	for (const auto& c : clusters)
	{
		const std::size_t np = c.beams.size();
		if (np < std::size_t(m_opts.minPoints))
		{
			++stats.tooFew;
			continue;
		}
		std::vector<Point2> pts;
		pts.reserve(np);
		double rmin = 1e9;
		for (auto i : c.beams)
		{
			pts.push_back(point(i));
			rmin = std::min<double>(rmin, scan.ranges[i]);
		}
		const double extent = std::hypot(pts.front().x - pts.back().x, pts.front().y - pts.back().y);
		// Beams spanned (including tolerated gaps), against those an object of maxDiameter fills.
		const long first = long(c.beams.front());
		long last = long(c.beams.back());
		if (last < first) last += long(n);	// cluster across the seam of a full-circle scan
		const long span = last - first + 1;
		const double halfD = 0.5 * m_opts.maxDiameter;
		const double expected = 2 * std::asin(std::min(1.0, halfD / (rmin + halfD))) / dphi + 1;
		if (extent > m_opts.maxDiameter || span > expected + m_opts.pointCountSlack)
		{
			++stats.tooLarge;
			continue;
		}
		const long w = std::max<long>(m_opts.isolationMinBeams,
			long(std::ceil(m_opts.isolationWidth / std::max(1e-6, rmin * dphi))));
		bool isolated = true;
		for (long k = 1; k <= w && isolated; ++k)
			isolated = !blocks(first - k, rmin) && !blocks(last + k, rmin);
		if (!isolated)
		{
			++stats.notIsolated;
			continue;
		}

		// Centre: a circle of the default radius behind the returns (a few returns of a 3-12 cm
		// object with ~1 cm range noise do not constrain a free radius).
		const CircleFitResult f = fitCircleFixedRadius(pts, m_opts.defaultRadius);
		if (!f.ok || f.rmsResidual > kMaxFixedFitRms)
		{
			++stats.badFit;
			continue;
		}
		BevLandmark lm;
		lm.numPoints = int(np);
		lm.x = f.cx;
		lm.y = f.cy;
		// Size: the angle the object subtends, from the beams it spans (each return stands for
		// one beam step): diameter = 2 d sin(span dphi / 2) at the centre's distance d.
		lm.radius = std::hypot(f.cx, f.cy) * std::sin(0.5 * double(span) * dphi);
		if (m_opts.classifyByDiameter)
			lm.cls = 2 * lm.radius >= m_opts.poleMinDiameter ? LandmarkClass::Pole : LandmarkClass::Trunk;
		out.push_back(lm);
	}
	mergeClose(out, m_opts.mergeDistance, stats.merged);
	stats.kept = int(out.size());
	if (statsOut) *statsOut = stats;
	return out;
}

std::vector<BevLandmark> LidarLandmarkDetector::detect(const PlanarScan& scan, LidarDetectionStats* stats) const
{
	auto lms = detectInSensorFrame(scan, stats);
	for (auto& lm : lms)
	{
		double gx, gy, gz;
		scan.sensorPose.composePoint(lm.x, lm.y, 0.0, gx, gy, gz);
		lm.x = gx;
		lm.y = gy;
	}
	return lms;
}
}  // namespace spf::frontend
