#include "libspf/frontend/LidarDetectionEvaluation.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace spf::frontend
{
bool alignReferences(const PlanarScan& scan, double maxRange, std::vector<ReferenceLandmark>& ref,
	mrpt::poses::CPose2D& correction)
{
	constexpr double kSurfaceRadius = 0.04;
	double tx = 0, ty = 0, th = 0;	// correction: p_ref_frame = R(th) p + t
	std::vector<std::pair<double, double>> pts;
	for (std::size_t i = 0; i < scan.size(); ++i)
		if (scan.valid[i] && scan.ranges[i] <= maxRange)
			pts.emplace_back(scan.ranges[i] * std::cos(scan.angles[i]), scan.ranges[i] * std::sin(scan.angles[i]));
	int support = 0;
	// The track heading can be off by tens of degrees near turns: coarse search of the
	// rotation first (score: returns within 0.1 m of a landmark surface).
	{
		int bestScore = -1;
		for (int deg = -45; deg <= 45; ++deg)
		{
			const double a = deg * M_PI / 180, c = std::cos(a), s = std::sin(a);
			int score = 0;
			for (const auto& [px, py] : pts)
			{
				const double x = c * px - s * py, y = s * px + c * py;
				for (const auto& r : ref)
					if (std::abs(std::hypot(x - r.x, y - r.y) - kSurfaceRadius) < 0.1)
					{
						++score;
						break;
					}
			}
			if (score > bestScore || (score == bestScore && std::abs(a) < std::abs(th))) bestScore = score, th = a;
		}
	}
	for (double gate : {0.40, 0.30, 0.20, 0.15, 0.12, 0.10})
	{
		const double c = std::cos(th), s = std::sin(th);
		// Procrustes on the associated pairs (point -> nearest landmark surface point).
		double mpx = 0, mpy = 0, mqx = 0, mqy = 0;
		std::vector<std::array<double, 4>> pairs;
		for (const auto& [px, py] : pts)
		{
			const double x = c * px - s * py + tx, y = s * px + c * py + ty;
			double best = gate;
			const ReferenceLandmark* bl = nullptr;
			for (const auto& r : ref)
			{
				const double d = std::abs(std::hypot(x - r.x, y - r.y) - kSurfaceRadius);
				if (d < best) best = d, bl = &r;
			}
			if (!bl) continue;
			const double dx = x - bl->x, dy = y - bl->y, dn = std::max(1e-9, std::hypot(dx, dy));
			pairs.push_back({px, py, bl->x + kSurfaceRadius * dx / dn, bl->y + kSurfaceRadius * dy / dn});
		}
		support = int(pairs.size());
		if (support < 12) return false;
		for (const auto& q : pairs) mpx += q[0], mpy += q[1], mqx += q[2], mqy += q[3];
		mpx /= support, mpy /= support, mqx /= support, mqy /= support;
		double sxx = 0, sxy = 0;
		for (const auto& q : pairs)
		{
			const double ax = q[0] - mpx, ay = q[1] - mpy, bx = q[2] - mqx, by = q[3] - mqy;
			sxx += ax * bx + ay * by;
			sxy += ax * by - ay * bx;
		}
		th = std::atan2(sxy, sxx);
		tx = mqx - (std::cos(th) * mpx - std::sin(th) * mpy);
		ty = mqy - (std::sin(th) * mpx + std::cos(th) * mpy);
	}
	if (std::hypot(tx, ty) > 0.5 || std::abs(th) > 50 * M_PI / 180) return false;
	// References into the corrected sensor frame: p = R(th)^T (q - t).
	const double c = std::cos(th), s = std::sin(th);
	for (auto& r : ref)
	{
		const double dx = r.x - tx, dy = r.y - ty;
		r.x = c * dx + s * dy;
		r.y = -s * dx + c * dy;
	}
	correction = mrpt::poses::CPose2D(tx, ty, th);
	return true;
}

SurveyedArea::SurveyedArea(const std::vector<Landmark>& landmarks, double margin) : m_margin(margin)
{
	std::vector<std::pair<double, double>> p;
	for (const auto& l : landmarks) p.emplace_back(l.x, l.y);
	std::sort(p.begin(), p.end());
	p.erase(std::unique(p.begin(), p.end()), p.end());
	if (p.size() < 3)
	{
		m_hull = p;
		return;
	}
	auto cross = [](const auto& o, const auto& a, const auto& b) {
		return (a.first - o.first) * (b.second - o.second) - (a.second - o.second) * (b.first - o.first);
	};
	// Andrew's monotone chain.
	std::vector<std::pair<double, double>> h(2 * p.size());
	std::size_t k = 0;
	for (std::size_t i = 0; i < p.size(); ++i)
	{
		while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
		h[k++] = p[i];
	}
	for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;)
	{
		while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
		h[k++] = p[i];
	}
	h.resize(k - 1);
	m_hull = std::move(h);
}

bool SurveyedArea::contains(double x, double y) const
{
	if (m_hull.empty()) return false;
	bool inside = m_hull.size() >= 3;
	double best = 1e300;
	for (std::size_t i = 0; i < m_hull.size(); ++i)
	{
		const auto& a = m_hull[i];
		const auto& b = m_hull[(i + 1) % m_hull.size()];
		const double ex = b.first - a.first, ey = b.second - a.second, px = x - a.first, py = y - a.second;
		const double len2 = ex * ex + ey * ey;
		const double t = len2 > 0 ? std::clamp((px * ex + py * ey) / len2, 0.0, 1.0) : 0.0;
		best = std::min(best, std::hypot(px - t * ex, py - t * ey));
		if (ex * py - ey * px < 0) inside = false;
	}
	return inside || best <= m_margin;
}

void hideOccluded(std::vector<ReferenceLandmark>& ref, const std::vector<std::pair<double, double>>& polar,
	double occluderRadius)
{
	for (std::size_t k = 0; k < ref.size(); ++k)
		for (std::size_t m = 0; m < ref.size(); ++m)
			if (m != k && polar[m].first < polar[k].first &&
				std::abs(std::remainder(polar[m].second - polar[k].second, 2 * M_PI)) < 2 * occluderRadius / polar[m].first)
				ref[k].counted = false;
}

void keepObservable(const PlanarScan& scan, double maxRange, std::vector<ReferenceLandmark>& ref)
{
	for (auto& r : ref)
	{
		int nearPts = 0;
		for (std::size_t b = 0; b < scan.size() && nearPts < 2; ++b)
			if (scan.valid[b] && scan.ranges[b] <= maxRange)
				nearPts += std::hypot(scan.ranges[b] * std::cos(scan.angles[b]) - r.x,
							   scan.ranges[b] * std::sin(scan.angles[b]) - r.y) < 0.12;
		r.counted = r.counted && nearPts >= 2;
	}
}

namespace
{
void addClusters(LidarDetectionStats& a, const LidarDetectionStats& b)
{
	a.clusters += b.clusters, a.tooFew += b.tooFew, a.tooLarge += b.tooLarge, a.notIsolated += b.notIsolated,
		a.badFit += b.badFit, a.merged += b.merged, a.offRow += b.offRow, a.kept += b.kept;
}
}  // namespace

void LidarEvaluationTotals::add(const LidarFrameEvaluation& f)
{
	all += f.all;
	unoccluded += f.unoccluded;
	observed += f.observed;
	addClusters(clusters, f.clusters);
	onWall += f.onWall;
	detections += long(f.detections.size());
	validBeams += f.validBeams;
	beams += f.beams;
	++frames;
}

void LidarEvaluationTotals::addUnaligned(const LidarFrameEvaluation& f)
{
	addClusters(clusters, f.clusters);
	++unaligned;
}

double LidarEvaluationTotals::observableFraction() const
{
	const int inRange = all.truePositives + all.falseNegatives;
	return inRange ? double(observed.truePositives + observed.falseNegatives) / inRange : 0.0;
}

LidarDetectionEvaluator::LidarDetectionEvaluator(
	const MapGeometry& map, const LidarLandmarkDetector& detector, LidarEvaluationOptions opts)
	: m_map(map), m_detector(detector), m_opts(opts)
{
}

bool LidarDetectionEvaluator::evaluate(
	const PlanarScan& scan, double sx, double sy, double sensorYaw, LidarFrameEvaluation& out) const
{
	const auto& opts = m_detector.options();
	const double maxR = opts.maxRange;
	out = LidarFrameEvaluation{};
	out.detections = m_detector.detectInSensorFrame(scan, &out.clusters);
	out.beams = int(scan.size());
	for (std::size_t b = 0; b < scan.size(); ++b) out.validBeams += scan.valid[b] ? 1 : 0;
	// Reference landmarks in the sensor frame; "visible" = in range and not hidden behind a
	// closer landmark (angular overlap of trunk-sized discs).
	const double c = std::cos(sensorYaw), s = std::sin(sensorYaw);
	auto& ref = out.inRange;
	std::vector<std::pair<double, double>> polar;  // range, bearing
	for (const auto& m : m_map.landmarks)
	{
		const double ex = m.x - sx, ey = m.y - sy;
		ReferenceLandmark r{c * ex + s * ey, -s * ex + c * ey, m.cls, true};
		const double rr = std::hypot(r.x, r.y);
		if (rr > maxR + 0.5) continue;
		r.counted = rr >= opts.minRange + 0.1 && rr <= maxR - 0.1;	// near the limits: optional
		ref.push_back(r);
		polar.emplace_back(rr, std::atan2(r.y, r.x));
	}
	if (m_opts.align && !alignReferences(scan, maxR, ref, out.correction)) return false;
	out.visible = ref;
	hideOccluded(out.visible, polar, m_opts.occluderRadius);
	out.observable = out.visible;
	keepObservable(scan, maxR, out.observable);
	out.observed = scoreDetections(out.detections, out.observable, m_opts.gate);
	// Detections on the semantic walls (the map the filter uses) within the wall gate:
	// a false positive there (a stake, an unsurveyed plant) still agrees with the map.
	for (const auto& d : out.detections)
	{
		double qx, qy;
		out.correction.composePoint(d.x, d.y, qx, qy);
		const double wx = sx + c * qx - s * qy, wy = sy + s * qx + c * qy;
		double best = 1e9;
		for (const auto& w : m_map.walls)
		{
			const double ex = w.x1 - w.x0, ey = w.y1 - w.y0, len2 = ex * ex + ey * ey;
			const double t = len2 > 0 ? std::clamp(((wx - w.x0) * ex + (wy - w.y0) * ey) / len2, 0.0, 1.0) : 0.0;
			best = std::min(best, std::hypot(wx - w.x0 - t * ex, wy - w.y0 - t * ey));
		}
		out.onWall += best <= m_opts.wallGate;
	}
	out.all = scoreDetections(out.detections, ref, m_opts.gate);
	out.unoccluded = scoreDetections(out.detections, out.visible, m_opts.gate);
	return true;
}
}  // namespace spf::frontend
