#include "libspf/frontend/LidarLandmarkDetector.h"

#include <mrpt/config/CConfigFileBase.h>

#include <algorithm>
#include <cmath>
#include <ostream>

#include "libspf/core/Error.h"
#include "libspf/core/NumericRange.h"
#include "libspf/core/YamlSection.h"
#include "libspf/frontend/CircleFit.h"
#include "libspf/frontend/RowFamily.h"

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
	rowSpacing = readNumber(c, s, "row_spacing", rowSpacing);
	rowTolerance = readNumber(c, s, "row_tolerance", rowTolerance);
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
	  << " rowSpacing=" << rowSpacing << " rowTolerance=" << rowTolerance
	  << " defaultRadius=" << defaultRadius << " classifyByDiameter=" << classifyByDiameter
	  << " poleMinDiameter=" << poleMinDiameter << "\n";
}

void TLidarLandmarkDetectorOptions::validate() const
{
	const OptionCheck need("LiDAR landmark detector options");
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
	need(rowSpacing == kRowSpacingFromMap || rowSpacing >= 0, "row_spacing must be >= 0 (0 = off) or -1 (from the map)");
	need(rowTolerance > 0 && (rowSpacing <= 0 || 2 * rowTolerance < rowSpacing),
		"row_tolerance must be > 0 and below half the row spacing");
	need(defaultRadius > 0, "default_radius must be > 0");
	need(poleMinDiameter > 0, "pole_min_diameter must be > 0");
}

void TLidarLandmarkDetectorOptions::resolveRowSpacing(const MapGeometry& map)
{
	if (rowSpacing == kRowSpacingFromMap) rowSpacing = mapRowSpacing(map);
}

LidarLandmarkDetector::LidarLandmarkDetector(TLidarLandmarkDetectorOptions opts) : m_opts(std::move(opts))
{
	m_opts.validate();
}

namespace
{
// Largest fixed-radius fit residual still accepted as "a round thing" [m].
constexpr double kMaxFixedFitRms = 0.03;

// The row family filters only when it holds this many times the returns of the best family
// more than 10 degrees away (docs/frontend.md: the sweep on the halves of rh_run1).
constexpr double kMinRowContrast = 1.2;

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

// The scan as the detector sees it: which beams it uses, and their points in the sensor frame.
struct ScanView
{
	const PlanarScan& scan;
	const TLidarLandmarkDetectorOptions& opts;
	std::size_t n;
	double dphi;  // |angular step|

	bool usable(std::size_t i) const
	{
		return scan.valid[i] && scan.ranges[i] >= opts.minRange && scan.ranges[i] <= opts.maxRange;
	}
	Point2 point(std::size_t i) const
	{
		return Point2{scan.ranges[i] * std::cos(double(scan.angles[i])), scan.ranges[i] * std::sin(double(scan.angles[i]))};
	}
};

// Adaptive breakpoint segmentation: consecutive usable beams (at most max_gap_beams missing
// between them) stay in one cluster while their distance is below the breakpoint distance.
std::vector<Cluster> segmentClusters(const ScanView& v)
{
	const double lambda = v.opts.breakpointLambdaDeg * M_PI / 180.0;
	auto joined = [&](std::size_t a, std::size_t b, std::size_t steps) {
		const double dth = v.dphi * steps;
		if (dth >= lambda) return false;
		const double dmax = v.scan.ranges[a] * std::sin(dth) / std::sin(lambda - dth) + 3 * v.opts.breakpointSigma;
		const Point2 pa = v.point(a), pb = v.point(b);
		return std::hypot(pa.x - pb.x, pa.y - pb.y) <= dmax;
	};

	// Order of traversal: for a full-circle scan start right after a break so that no
	// cluster is split across the seam.
	std::size_t start = 0;
	if (v.scan.wrapsAround)
		for (std::size_t i = 0; i < v.n; ++i)
			if (!v.usable(i))
			{
				start = (i + 1) % v.n;
				break;
			}

	std::vector<Cluster> clusters;
	Cluster cur;
	std::size_t lastPos = 0;  // traversal position of the last usable beam of `cur`
	for (std::size_t pos = 0; pos < v.n; ++pos)
	{
		const std::size_t i = (start + pos) % v.n;
		if (!v.usable(i)) continue;
		if (!cur.beams.empty())
		{
			const std::size_t steps = pos - lastPos;
			if (steps - 1 > std::size_t(v.opts.maxGapBeams) || !joined(cur.beams.back(), i, steps))
			{
				clusters.push_back(std::move(cur));
				cur = Cluster{};
			}
		}
		cur.beams.push_back(i);
		lastPos = pos;
	}
	if (!cur.beams.empty()) clusters.push_back(std::move(cur));
	return clusters;
}

// No return nearer than rmin + isolation_margin within the isolation width on either side of
// the beams first..last (a trunk stands free; a wall or a hedge does not).
bool isIsolated(const ScanView& v, long first, long last, double rmin)
{
	const long n = long(v.n);
	// Is beam j (raw, any range) evidence against isolation?
	auto blocks = [&](long j) {
		if (j < 0 || j >= n)
		{
			if (!v.scan.wrapsAround) return true;  // beyond the field of view: cannot tell, reject
			j = (j % n + n) % n;
		}
		const auto jj = std::size_t(j);
		if (!v.scan.valid[jj] || !std::isfinite(v.scan.ranges[jj])) return false;
		const double r = v.scan.ranges[jj];
		if (r < v.opts.minRange) return false;	// body/noise returns are not occluders
		return r < rmin + v.opts.isolationMargin;
	};
	const long w = std::max<long>(v.opts.isolationMinBeams,
		long(std::ceil(v.opts.isolationWidth / std::max(1e-6, rmin * v.dphi))));
	for (long k = 1; k <= w; ++k)
		if (blocks(first - k) || blocks(last + k)) return false;
	return true;
}

enum class Rejection
{
	None,
	TooFew,
	TooLarge,
	NotIsolated,
	BadFit
};

// One cluster: the landmark it is, or why it is none.
Rejection toLandmark(const ScanView& v, const Cluster& c, BevLandmark& lm)
{
	const TLidarLandmarkDetectorOptions& o = v.opts;
	const std::size_t np = c.beams.size();
	if (np < std::size_t(o.minPoints)) return Rejection::TooFew;
	std::vector<Point2> pts;
	pts.reserve(np);
	double rmin = 1e9;
	for (auto i : c.beams)
	{
		pts.push_back(v.point(i));
		rmin = std::min<double>(rmin, v.scan.ranges[i]);
	}
	const double extent = std::hypot(pts.front().x - pts.back().x, pts.front().y - pts.back().y);
	// Beams spanned (including tolerated gaps), against those an object of maxDiameter fills.
	const long first = long(c.beams.front());
	long last = long(c.beams.back());
	if (last < first) last += long(v.n);  // cluster across the seam of a full-circle scan
	const long span = last - first + 1;
	const double halfD = 0.5 * o.maxDiameter;
	const double expected = 2 * std::asin(std::min(1.0, halfD / (rmin + halfD))) / v.dphi + 1;
	if (extent > o.maxDiameter || span > expected + o.pointCountSlack) return Rejection::TooLarge;
	if (!isIsolated(v, first, last, rmin)) return Rejection::NotIsolated;

	// Centre: a circle of the default radius behind the returns (a few returns of a 3-12 cm
	// object with ~1 cm range noise do not constrain a free radius).
	const CircleFitResult f = fitCircleFixedRadius(pts, o.defaultRadius);
	if (!f.ok || f.rmsResidual > kMaxFixedFitRms) return Rejection::BadFit;
	lm = BevLandmark{};
	lm.numPoints = int(np);
	lm.x = f.cx;
	lm.y = f.cy;
	// Size: the angle the object subtends, from the beams it spans (each return stands for
	// one beam step): diameter = 2 d sin(span dphi / 2) at the centre's distance d.
	lm.radius = std::hypot(f.cx, f.cy) * std::sin(0.5 * double(span) * v.dphi);
	if (o.classifyByDiameter) lm.cls = 2 * lm.radius >= o.poleMinDiameter ? LandmarkClass::Pole : LandmarkClass::Trunk;
	return Rejection::None;
}

// Drops the detections off the row family fitted to all usable returns, when the family stands
// out (in a headland the row ends, a hedge and the turn's clutter can explain the returns about
// as well in another direction: then nothing is dropped). Returns how many were dropped.
int dropOffRow(const ScanView& v, std::vector<BevLandmark>& lms)
{
	std::vector<Point2> all;
	for (std::size_t i = 0; i < v.n; ++i)
		if (v.usable(i)) all.push_back(v.point(i));
	const RowFamily rows = fitRowFamily(all, v.opts.rowSpacing, v.opts.rowTolerance);
	if (rows.support < kMinRowContrast * rows.rivalSupport) return 0;
	const auto before = lms.size();
	lms.erase(std::remove_if(lms.begin(), lms.end(),
				  [&](const BevLandmark& l) { return rows.offset(l.x, l.y) > v.opts.rowTolerance; }),
		lms.end());
	return int(before - lms.size());
}
}  // namespace

std::vector<BevLandmark> LidarLandmarkDetector::detectInSensorFrame(
	const PlanarScan& scan, LidarDetectionStats* statsOut) const
{
	scan.validate("LiDAR scan");
	LidarDetectionStats stats;
	std::vector<BevLandmark> out;
	if (scan.size() >= 2)
	{
		const ScanView view{scan, m_opts, scan.size(), std::abs(scan.angularStep())};
		const auto clusters = segmentClusters(view);
		stats.clusters = int(clusters.size());
		for (const auto& c : clusters)
		{
			BevLandmark lm;
			switch (toLandmark(view, c, lm))
			{
				case Rejection::None: out.push_back(lm); break;
				case Rejection::TooFew: ++stats.tooFew; break;
				case Rejection::TooLarge: ++stats.tooLarge; break;
				case Rejection::NotIsolated: ++stats.notIsolated; break;
				case Rejection::BadFit: ++stats.badFit; break;
			}
		}
		mergeClose(out, m_opts.mergeDistance, stats.merged);
		if (m_opts.rowSpacing > 0 && !out.empty()) stats.offRow = dropOffRow(view, out);
	}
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
