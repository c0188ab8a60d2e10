#include "libspf/sim/Trajectory.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "libspf/core/Error.h"

namespace spf::sim
{
SerpentinePath::SerpentinePath(const Site& site, const TrajectoryParams& p)
	: m_frame(site.frame), m_reverse(p.reverse)
{
	if (site.rows.empty()) throw Error("trajectory: the site has no rows");
	if (p.corridors != "inner" && p.corridors != "all")
		throw Error("trajectory: 'corridors' must be 'inner' or 'all', not '" + p.corridors + "'");
	std::vector<double> lanes;
	const auto& rows = site.rows;
	for (std::size_t i = 0; i + 1 < rows.size(); ++i) lanes.push_back(0.5 * (rows[i].l + rows[i + 1].l));
	if (p.corridors == "all" || lanes.empty())
	{
		const double spacing = rows.size() > 1 ? rows[1].l - rows[0].l : 2.5;
		const double spacingEnd = rows.size() > 1 ? rows.back().l - rows[rows.size() - 2].l : 2.5;
		lanes.insert(lanes.begin(), rows.front().l - 0.5 * spacing);
		lanes.push_back(rows.back().l + 0.5 * spacingEnd);
		if (rows.size() == 1) lanes.erase(lanes.begin() + 1, lanes.end() - 1);
	}
	double s0 = 1e300, s1 = -1e300;
	for (const auto& r : rows) s0 = std::min(s0, r.sBegin), s1 = std::max(s1, r.sEnd);
	s0 -= p.headlandExtension;
	s1 += p.headlandExtension;
	m_corridors = static_cast<int>(lanes.size());

	double at = 0;
	for (std::size_t k = 0; k < lanes.size(); ++k)
	{
		const bool forward = (k % 2 == 0);
		Piece line{forward ? s0 : s1, lanes[k], forward ? 0.0 : M_PI, 0.0, s1 - s0, at};
		m_pieces.push_back(line);
		at += line.length;
		if (k + 1 < lanes.size())
		{
			const double radius = 0.5 * (lanes[k + 1] - lanes[k]);
			if (!(radius > 0)) throw Error("trajectory: corridors are not ordered across the rows");
			// Heading +s turning towards +l is a positive turn in the (s, l) plane; heading -s
			// towards +l a negative one.
			const double kappa = (forward ? 1.0 : -1.0) / radius;
			Piece arc{forward ? s1 : s0, lanes[k], forward ? 0.0 : M_PI, kappa, M_PI * radius, at};
			m_pieces.push_back(arc);
			at += arc.length;
		}
	}
	m_length = at;
	if (p.startAt < 0 || p.startAt >= m_length) throw Error("trajectory: 'start_at' outside the path");

	for (double d = 0;; d += 0.05)
	{
		double x, y, yaw;
		pose(std::min(d, m_length), x, y, yaw);
		m_sampleX.push_back(x);
		m_sampleY.push_back(y);
		if (d >= m_length) break;
	}
	m_bx0 = *std::min_element(m_sampleX.begin(), m_sampleX.end());
	m_bx1 = *std::max_element(m_sampleX.begin(), m_sampleX.end());
	m_by0 = *std::min_element(m_sampleY.begin(), m_sampleY.end());
	m_by1 = *std::max_element(m_sampleY.begin(), m_sampleY.end());
}

void SerpentinePath::rowFramePoint(double d, double& s, double& l, double& ds, double& dl) const
{
	d = std::clamp(d, 0.0, m_length);
	if (m_reverse) d = m_length - d;
	auto it = std::upper_bound(
		m_pieces.begin(), m_pieces.end(), d, [](double v, const Piece& pc) { return v < pc.start; });
	const Piece& pc = *std::prev(it == m_pieces.begin() ? std::next(it) : it);
	const double a = std::clamp(d - pc.start, 0.0, pc.length);
	if (pc.kappa == 0)
	{
		ds = std::cos(pc.theta0);
		dl = std::sin(pc.theta0);
		s = pc.s0 + a * ds;
		l = pc.l0 + a * dl;
	}
	else
	{
		const double th = pc.theta0 + pc.kappa * a;
		s = pc.s0 + (std::sin(th) - std::sin(pc.theta0)) / pc.kappa;
		l = pc.l0 - (std::cos(th) - std::cos(pc.theta0)) / pc.kappa;
		ds = std::cos(th);
		dl = std::sin(th);
	}
	if (m_reverse) ds = -ds, dl = -dl;
}

void SerpentinePath::pose(double d, double& x, double& y, double& yaw) const
{
	double s, l, ds, dl;
	rowFramePoint(d, s, l, ds, dl);
	m_frame.toLocal(s, l, x, y);
	yaw = m_frame.heading(s, l, ds, dl);
}

bool SerpentinePath::inTurn(double d) const
{
	d = std::clamp(d, 0.0, m_length);
	if (m_reverse) d = m_length - d;
	for (const auto& pc : m_pieces)
		if (d >= pc.start && d <= pc.start + pc.length) return pc.kappa != 0;
	return false;
}

bool SerpentinePath::near(double x, double y, double clearance) const
{
	if (x < m_bx0 - clearance || x > m_bx1 + clearance || y < m_by0 - clearance || y > m_by1 + clearance)
		return false;
	const double c2 = clearance * clearance;
	for (std::size_t i = 0; i < m_sampleX.size(); ++i)
	{
		const double dx = x - m_sampleX[i], dy = y - m_sampleY[i];
		if (dx * dx + dy * dy < c2) return true;
	}
	return false;
}

std::vector<TruthSample> simulateMotion(
	const SerpentinePath& path, const TrajectoryParams& p, std::vector<MotionEvent> events, double rate)
{
	if (!(rate > 0)) throw Error("trajectory: the frame rate must be positive");
	if (!(p.speed > 0) || !(p.turnSpeed > 0)) throw Error("trajectory: speeds must be positive");
	std::stable_sort(events.begin(), events.end(), [](const MotionEvent& a, const MotionEvent& b) { return a.at < b.at; });
	std::vector<TruthSample> out;
	const double dt = 1.0 / rate;
	double pos = p.startAt;
	double stopUntil = -1, reverseLeft = 0;
	bool teleported = false;
	std::size_t nextEvent = 0;
	const double maxT = p.maxDuration > 0 ? p.maxDuration : 1e9;
	for (long k = 0;; ++k)
	{
		const double t = k * dt;
		if (t > maxT) break;
		TruthSample s;
		s.t = t;
		s.pathPos = pos;
		s.teleported = teleported;
		s.inTurn = path.inTurn(pos);
		path.pose(pos, s.x, s.y, s.yaw);
		out.push_back(s);
		teleported = false;
		if (pos >= path.length() && reverseLeft <= 0) break;
		if (k > 100000000) throw Error("trajectory: motion does not terminate");

		// Events due before the next frame take effect from the next frame on.
		const double tNext = t + dt;
		while (nextEvent < events.size() && events[nextEvent].at < tNext)
		{
			const MotionEvent& e = events[nextEvent++];
			switch (e.type)
			{
				case MotionEvent::Type::Stop: stopUntil = std::max(stopUntil, e.at + e.duration); break;
				case MotionEvent::Type::Reverse: reverseLeft += e.distance; break;
				case MotionEvent::Type::Kidnap:
					pos = std::clamp(e.absolute ? e.to : pos + e.to, 0.0, path.length());
					teleported = true;
					break;
			}
		}
		if (teleported) continue;
		if (tNext <= stopUntil) continue;
		const double v = path.inTurn(pos) ? p.turnSpeed : p.speed;
		if (reverseLeft > 0)
		{
			const double step = std::min(reverseLeft, v * dt);
			reverseLeft -= step;
			pos = std::max(0.0, pos - step);
			if (pos == 0.0) reverseLeft = 0;
		}
		else
			pos = std::min(path.length(), pos + v * dt);
	}
	return out;
}

namespace
{
void checkRoute(const std::vector<TumPose>& route, const std::string& name)
{
	if (route.size() < 2) throw Error("trajectory: route " + name + ": needs at least 2 poses");
	for (std::size_t i = 1; i < route.size(); ++i)
		if (!(route[i].t > route[i - 1].t))
			throw Error("trajectory: route " + name + ": timestamps must increase (pose " + std::to_string(i + 1) + ")");
}

/** A planar track sampled at the frames: time from the start [s], position [m]. */
struct Track
{
	std::vector<double> t, x, y;
};

/** The route's positions, linearly interpolated, at every frame of its duration (driven
 * backwards for a reverse drive). */
Track sampleRoute(const std::vector<TumPose>& route, bool reverse, double rate)
{
	const double t0 = route.front().t, duration = route.back().t - t0;
	// Route time of simulated time t (backwards for a reverse drive).
	const auto routeTime = [&](double t) { return reverse ? route.back().t - t : t0 + t; };
	Track tr;
	std::size_t k = 0;
	for (long i = 0;; ++i)
	{
		const double t = i / rate;
		if (t > duration + 1e-9) break;
		const double rt = routeTime(t);
		while (k + 2 < route.size() && route[k + 1].t < rt) ++k;
		while (k > 0 && route[k].t > rt) --k;
		const TumPose &a = route[k], &b = route[k + 1];
		const double w = std::clamp((rt - a.t) / (b.t - a.t), 0.0, 1.0);
		tr.t.push_back(t);
		tr.x.push_back(a.x + w * (b.x - a.x));
		tr.y.push_back(a.y + w * (b.y - a.y));
	}
	return tr;
}

/** Path length up to each sample [m]. */
std::vector<double> arcLength(const Track& tr)
{
	std::vector<double> arc(tr.t.size(), 0.0);
	for (std::size_t i = 1; i < tr.t.size(); ++i) arc[i] = arc[i - 1] + std::hypot(tr.x[i] - tr.x[i - 1], tr.y[i] - tr.y[i - 1]);
	return arc;
}

/** The recorded track carries its receiver's jitter (a centimetre-grade RTK fix still
 * wobbles the heading of a 1 m chord by about a degree a frame): positions are averaged
 * over +-kSmooth metres of path, so that the robot drives the route, not the jitter. */
void smoothAlongPath(Track& tr)
{
	constexpr double kSmooth = 0.5;
	const std::size_t n = tr.t.size();
	const std::vector<double> along = arcLength(tr);
	std::vector<double> cx(n + 1, 0.0), cy(n + 1, 0.0);
	for (std::size_t i = 0; i < n; ++i) cx[i + 1] = cx[i] + tr.x[i], cy[i + 1] = cy[i] + tr.y[i];
	std::vector<double> sx(n), sy(n);
	for (std::size_t i = 0; i < n; ++i)
	{
		// Symmetric window, narrowed at the route's ends so that they stay where they are.
		const double w = std::min({kSmooth, along[i], along.back() - along[i]});
		const std::size_t lo = std::size_t(std::lower_bound(along.begin(), along.end(), along[i] - w) - along.begin());
		const std::size_t hi = std::size_t(std::upper_bound(along.begin(), along.end(), along[i] + w) - along.begin());
		sx[i] = (cx[hi] - cx[lo]) / double(hi - lo);
		sy[i] = (cy[hi] - cy[lo]) / double(hi - lo);
	}
	tr.x.swap(sx);
	tr.y.swap(sy);
}

/** Heading: direction of the chord between the points of the track 1 m of path before and
 * after (interpolated by arc length, so it turns continuously and holds while the robot
 * stands still). */
std::vector<double> chordHeadings(const Track& tr, const std::vector<double>& arc)
{
	const auto& xs = tr.x;
	const auto& ys = tr.y;
	const auto at = [&](double d, double& x, double& y) {
		d = std::clamp(d, 0.0, arc.back());
		const std::size_t k = std::min<std::size_t>(
			tr.t.size() - 2, std::size_t(std::upper_bound(arc.begin(), arc.end(), d) - arc.begin()) - (d > 0 ? 1 : 0));
		const double len = arc[k + 1] - arc[k], w = len > 0 ? std::clamp((d - arc[k]) / len, 0.0, 1.0) : 0.0;
		x = xs[k] + w * (xs[k + 1] - xs[k]);
		y = ys[k] + w * (ys[k + 1] - ys[k]);
	};
	std::vector<double> yaw(tr.t.size(), 0.0);
	for (std::size_t i = 0; i < tr.t.size(); ++i)
	{
		double x0, y0, x1, y1;
		at(arc[i] - 1.0, x0, y0);
		at(arc[i] + 1.0, x1, y1);
		yaw[i] = std::atan2(y1 - y0, x1 - x0);
	}
	return yaw;
}

/** The samples from startAt metres of path on, for at most maxDuration, time restarting at 0;
 * a sample turning faster than 10 deg/s is in a turn. */
std::vector<TruthSample> truthSamples(const Track& tr, const std::vector<double>& yaw, const TrajectoryParams& p)
{
	const auto& ts = tr.t;
	std::vector<TruthSample> out;
	double along = 0;
	const double maxT = p.maxDuration > 0 ? p.maxDuration : 1e300;
	double tStart = -1;
	for (std::size_t i = 0; i < ts.size(); ++i)
	{
		if (i > 0) along += std::hypot(tr.x[i] - tr.x[i - 1], tr.y[i] - tr.y[i - 1]);
		if (along < p.startAt) continue;
		if (tStart < 0) tStart = ts[i];
		if (ts[i] - tStart > maxT + 1e-9) break;
		TruthSample s;
		s.t = ts[i] - tStart;
		s.x = tr.x[i];
		s.y = tr.y[i];
		s.yaw = yaw[i];
		s.pathPos = along;
		const std::size_t j = i + 1 < ts.size() ? i + 1 : i, h = i > 0 ? i - 1 : i;
		const double turnRate =
			j > h ? std::abs(std::remainder(yaw[j] - yaw[h], 2 * M_PI)) / (ts[j] - ts[h]) : 0.0;
		s.inTurn = turnRate > 10 * M_PI / 180;
		out.push_back(s);
	}
	return out;
}
}  // namespace

std::vector<TruthSample> routeMotion(const std::vector<TumPose>& route, const TrajectoryParams& p, double rate)
{
	if (!(rate > 0)) throw Error("trajectory: the frame rate must be positive");
	checkRoute(route, p.route);
	Track tr = sampleRoute(route, p.reverse, rate);
	smoothAlongPath(tr);
	const std::vector<double> arc = arcLength(tr);
	if (!(arc.back() > 0.1)) throw Error("trajectory: route " + p.route + ": the route never moves");
	std::vector<TruthSample> samples = truthSamples(tr, chordHeadings(tr, arc), p);
	if (samples.empty()) throw Error("trajectory: 'start_at' beyond the end of the route " + p.route);
	return samples;
}

}  // namespace spf::sim
