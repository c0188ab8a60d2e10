#include "libspf/map/SurveyMapBuilder.h"

#include <limits>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <regex>
#include <sstream>

#include "libspf/core/Error.h"
#include "libspf/geometry/RowGeometry.h"

namespace spf
{
std::vector<Wall> wallsFromOrderedLandmarks(const std::vector<Landmark>& lms)
{
	std::vector<Wall> walls;
	for (std::size_t i = 0; i + 1 < lms.size(); ++i)
	{
		const Landmark& a = lms[i];
		const Landmark& b = lms[i + 1];
		if (a.row != b.row) continue;
		// The paper's rule: a segment touching a pole is a pole wall, trunk-trunk is trunk.
		const bool pole = a.cls == LandmarkClass::Pole || b.cls == LandmarkClass::Pole;
		walls.push_back({a.x, a.y, b.x, b.y, pole ? LandmarkClass::Pole : LandmarkClass::Trunk, a.row});
	}
	return walls;
}

namespace
{
using rows::P2;

std::string metres(double v)
{
	std::ostringstream ss;
	ss.setf(std::ios::fixed);
	ss.precision(3);
	ss << v << " m";
	return ss.str();
}

/** A surveyed position waiting for the origin to be known. */
struct PendingPoint
{
	GeodeticPoint geo;
	bool hasHeight = false;
	LandmarkClass cls = LandmarkClass::Trunk;
	std::string rowId, id, label;
};
struct PendingLine
{
	std::vector<GeodeticPoint> geo;
	bool hasHeight = false;
	std::string rowId, id, label;
};

/** A landmark in the local frame, before ordering. `seq` is the source order. */
// Consecutive landmarks of a row are a few metres apart (vines about 1 m, posts about 5 m,
// gaps of missing vines some metres more): farther than this is a wrong coordinate.
constexpr double kMaxNeighbourGapM = 50.0;

double distance(const P2& a, const P2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

struct Candidate
{
	P2 p;
	LandmarkClass cls = LandmarkClass::Trunk;
	std::string rowId, id, label;
	std::size_t seq = 0;
	bool dropped = false;
};

struct RowData
{
	std::vector<std::size_t> members;  //!< indices into the candidates
	std::vector<std::vector<P2>> lines;	 //!< row lines given for this row
};

class Builder
{
   public:
	Builder(const Survey& s, const SurveyConfig& c, BuildReport& r) : m_survey(s), m_cfg(c), m_report(r) {}

	MapGeometry run()
	{
		collect();
		if (m_points.empty() && m_lines.empty())
			throw Error(m_survey.path + ": no landmarks (all " + std::to_string(m_survey.features.size()) + " features skipped)");
		MapGeometry g;
		g.origin = chooseOrigin();
		makeCandidates(g.origin);
		checkSpread(g.origin);
		checkDuplicates();
		groupRows();
		std::vector<std::string> names;
		for (const auto& kv : m_rows) names.push_back(kv.first);
		std::sort(names.begin(), names.end(), rows::naturalLess);

		std::vector<std::vector<std::size_t>> ordered;
		for (const auto& n : names) ordered.push_back(orderRow(n, m_rows[n]));
		orientRows(ordered);
		for (std::size_t r = 0; r < names.size(); ++r)
		{
			checkRow(names[r], m_rows[names[r]], ordered[r]);
			g.rowNames.push_back(names[r]);
			std::vector<Landmark> row;
			for (auto i : ordered[r])
			{
				const Candidate& c = m_cands[i];
				row.push_back({c.p.x, c.p.y, c.cls, static_cast<int>(r), c.id});
			}
			addEndAssemblies(names[r], row);
			g.landmarks.insert(g.landmarks.end(), row.begin(), row.end());
		}
		g.walls = wallsFromOrderedLandmarks(g.landmarks);
		return g;
	}

   private:
	/** Continues an ordered row by the configured end-assembly length at both ends, along the
	 * line through its outermost landmarks. Added after the origin is chosen: the assemblies
	 * are not surveyed coordinates and must not move the local frame. */
	void addEndAssemblies(const std::string& rowName, std::vector<Landmark>& row)
	{
		const double len = m_cfg.endAssemblyLength;
		if (len <= 0.0 || row.size() < 2) return;
		const Landmark first = row.front(), last = row.back();
		const double span = std::hypot(last.x - first.x, last.y - first.y);
		if (span <= 0.0) return;
		const double ux = (last.x - first.x) / span, uy = (last.y - first.y) / span;
		row.insert(row.begin(), {first.x - len * ux, first.y - len * uy, LandmarkClass::Pole, first.row, rowName + ":end_assembly_start"});
		row.push_back({last.x + len * ux, last.y + len * uy, LandmarkClass::Pole, last.row, rowName + ":end_assembly_end"});
		m_report.endAssemblies += 2;
	}

	[[noreturn]] void fail(const std::string& msg) const { throw Error(m_survey.path + ": " + msg); }

	void problem(CheckPolicy policy, const std::string& msg)
	{
		if (policy == CheckPolicy::Error) fail(msg);
		m_report.warnings.push_back(msg);
	}

	std::string rowIdOf(const SurveyFeature& f, const RowIdRule& rule, const std::string& configKey) const
	{
		const std::string& value = m_survey.requireAttribute(f, rule.attribute);
		if (rule.pattern.empty()) return value;
		std::smatch m;
		const std::regex re(rule.pattern);
		if (!std::regex_search(value, m, re))
			m_survey.fail(
				f, "row attribute '" + rule.attribute + "' = '" + value + "' does not match the pattern '" +
					   rule.pattern + "' (" + configKey + ")");
		const std::string id = m.size() > 1 ? m[1].str() : m[0].str();
		if (id.empty()) m_survey.fail(f, "empty row id from '" + rule.attribute + "' = '" + value + "'");
		return id;
	}

	std::string idOf(const SurveyFeature& f) const { return f.name.empty() ? "FID" + std::to_string(f.fid) : f.name; }

	void collect()
	{
		std::map<std::string, std::pair<std::size_t, std::string>> unknown;  // value -> {count, first label}
		for (const SurveyFeature& f : m_survey.features)
		{
			if (f.kind == SurveyFeature::Kind::Lines)
			{
				++m_report.lineFeatures;
				const std::string row = rowIdOf(f, m_cfg.rowLines.row, "row_lines.row");
				for (std::size_t k = 0; k < f.parts.size(); ++k)
				{
					const std::string suffix = f.parts.size() > 1 ? " line " + std::to_string(k) : "";
					// Row lines are named by their row unless the feature has a name of its own.
					const std::string id = f.name.empty() ? row : f.name;
					m_lines.push_back({f.parts[k], f.hasHeight, row, id + (f.parts.size() > 1 ? "/" + std::to_string(k) : ""), f.label() + suffix});
				}
				continue;
			}
			++m_report.pointFeatures;
			const std::string& value = m_survey.requireAttribute(f, m_cfg.classAttribute);
			const auto cls = m_cfg.classValues.find(value);
			if (cls == m_cfg.classValues.end())
			{
				if (m_cfg.unknownClassPolicy == CheckPolicy::Error)
					m_survey.fail(f, "unknown class '" + value + "' in attribute '" + m_cfg.classAttribute + "' (config classes.values)");
				auto& u = unknown[value];
				if (u.first++ == 0) u.second = f.label();
				++m_report.skippedFeatures;
				continue;
			}
			auto rule = m_cfg.rowRules.find(value);
			if (rule == m_cfg.rowRules.end()) rule = m_cfg.rowRules.find("default");
			if (rule == m_cfg.rowRules.end())
				m_survey.fail(f, "no row rule for class value '" + value + "' (config rows." + value + ")");
			const std::string row = rowIdOf(f, rule->second, "rows." + rule->first);
			for (std::size_t k = 0; k < f.parts.size(); ++k)
			{
				const std::string suffix = f.parts.size() > 1 ? " point " + std::to_string(k) : "";
				m_points.push_back({f.parts[k].front(), f.hasHeight, cls->second, row,
									idOf(f) + (f.parts.size() > 1 ? "/" + std::to_string(k) : ""), f.label() + suffix});
			}
		}
		for (const auto& [value, u] : unknown)
			m_report.warnings.push_back(
				"skipped " + std::to_string(u.first) + " feature(s) of unknown class '" + value + "' (attribute '" +
				m_cfg.classAttribute + "'), first: " + u.second);
	}

	GeoOrigin chooseOrigin() const
	{
		if (m_cfg.origin) return GeoOrigin(m_cfg.origin->lat_deg, m_cfg.origin->lon_deg, m_cfg.origin->height_m);
		// The centroid of every surveyed coordinate; plain means of lat/lon are exact enough
		// for a vineyard (the origin only needs to be near the data).
		double lat = 0, lon = 0, h = 0;
		std::size_t n = 0, nh = 0;
		auto add = [&](const GeodeticPoint& p, bool hasH) {
			lat += p.lat_deg;
			lon += p.lon_deg;
			++n;
			if (hasH)
			{
				h += p.height_m;
				++nh;
			}
		};
		for (const auto& p : m_points) add(p.geo, p.hasHeight);
		for (const auto& l : m_lines)
			for (const auto& p : l.geo) add(p, l.hasHeight);
		return GeoOrigin(lat / n, lon / n, nh ? h / nh : 0.0);
	}

	P2 local(const GeoOrigin& o, GeodeticPoint p, bool hasHeight) const
	{
		// 2-D surveys lie on the origin's height, so that they are not tilted by the plane.
		if (!hasHeight) p.height_m = o.heightM();
		const auto e = o.toLocal(p);
		return {e.x, e.y};
	}

	void add(Candidate c)
	{
		c.seq = m_cands.size();
		m_cands.push_back(std::move(c));
	}

	void makeCandidates(const GeoOrigin& o)
	{
		for (const auto& p : m_points) add({local(o, p.geo, p.hasHeight), p.cls, p.rowId, p.id, p.label});
		for (const auto& l : m_lines)
		{
			std::vector<P2> v;
			for (const auto& g : l.geo) v.push_back(local(o, g, l.hasHeight));
			m_lineOfRow[l.rowId].push_back(v);
			int trunkNo = 0;
			for (std::size_t i = 0; i < v.size(); ++i)
			{
				add({v[i], LandmarkClass::Pole, l.rowId, l.id + "/post" + std::to_string(i), "post " + std::to_string(i) + " (vertex) of " + l.label});
				++m_report.linePosts;
				if (i + 1 == v.size()) break;
				const double dx = v[i + 1].x - v[i].x, dy = v[i + 1].y - v[i].y;
				const double span = std::hypot(dx, dy);
				if (span <= 0) continue;  // repeated vertex: the duplicate check reports it
				for (double s : rows::trunkOffsetsInSpan(span, m_cfg.rowLines.trunkSpacing, m_cfg.rowLines.postClearance))
				{
					add({{v[i].x + dx * s / span, v[i].y + dy * s / span}, LandmarkClass::Trunk, l.rowId,
						 l.id + "/trunk" + std::to_string(trunkNo), "trunk " + std::to_string(trunkNo) + " interpolated on " + l.label});
					++trunkNo;
					++m_report.interpolatedTrunks;
				}
			}
		}
	}

	/** Landmarks that all coincide (coordinates zeroed, denormal or cut to a few digits) give
	 * no map whatever the duplicate policy: an error naming where they are. */
	void checkSpread(const GeoOrigin& origin) const
	{
		if (m_cands.size() < 2) return;
		double x0 = m_cands[0].p.x, x1 = x0, y0 = m_cands[0].p.y, y1 = y0;
		for (const auto& c : m_cands)
		{
			x0 = std::min(x0, c.p.x), x1 = std::max(x1, c.p.x);
			y0 = std::min(y0, c.p.y), y1 = std::max(y1, c.p.y);
		}
		const double spread = std::hypot(x1 - x0, y1 - y0);
		if (spread >= std::max(m_cfg.duplicates.distance, 1e-3)) return;
		char where[128];
		std::snprintf(where, sizeof(where), "lat %.9f, lon %.9f", origin.latDeg(), origin.lonDeg());
		fail("all " + std::to_string(m_cands.size()) + " landmarks lie within " + metres(spread) + " of each other (at " +
			 where + "): the coordinates are degenerate (zero, denormal or truncated?), no map can be built");
	}

	void checkDuplicates()
	{
		const double d = m_cfg.duplicates.distance;
		if (d <= 0) return;
		std::vector<std::size_t> byX(m_cands.size());
		std::iota(byX.begin(), byX.end(), 0);
		std::sort(byX.begin(), byX.end(), [&](auto a, auto b) { return m_cands[a].p.x < m_cands[b].p.x; });
		for (std::size_t a = 0; a < byX.size(); ++a)
			for (std::size_t b = a + 1; b < byX.size() && m_cands[byX[b]].p.x - m_cands[byX[a]].p.x < d; ++b)
			{
				Candidate* first = &m_cands[byX[a]];
				Candidate* second = &m_cands[byX[b]];
				if (first->dropped || second->dropped) continue;
				const double dist = std::hypot(first->p.x - second->p.x, first->p.y - second->p.y);
				if (dist >= d) continue;
				if (second->seq < first->seq) std::swap(first, second);
				problem(
					m_cfg.duplicates.policy, "duplicate landmarks " + metres(dist) + " apart (threshold " + metres(d) +
												 "): " + first->label + " [row " + first->rowId + "] and " + second->label +
												 " [row " + second->rowId + "]" +
												 (m_cfg.duplicates.policy == CheckPolicy::Error ? "" : "; the second is dropped"));
				second->dropped = true;
				++m_report.droppedDuplicates;
			}
	}

	void groupRows()
	{
		for (const auto& c : m_cands)
			if (!c.dropped) m_rows[c.rowId].members.push_back(c.seq);
		for (auto& [id, lines] : m_lineOfRow) m_rows[id].lines = lines;
	}

	std::vector<P2> positions(const std::vector<std::size_t>& idx) const
	{
		std::vector<P2> p;
		for (auto i : idx) p.push_back(m_cands[i].p);
		return p;
	}

	/** Along the row's own line when it has exactly one, else along its principal axis. */
	std::vector<std::size_t> orderRow(const std::string& id, const RowData& row) const
	{
		const auto pts = positions(row.members);
		std::vector<double> key(pts.size());
		if (row.lines.size() == 1)
			for (std::size_t i = 0; i < pts.size(); ++i) key[i] = rows::arcParameter(pts[i], row.lines.front());
		else
		{
			const auto axis = rows::principalAxis(pts);
			for (std::size_t i = 0; i < pts.size(); ++i) key[i] = axis.along(pts[i]);
		}
		std::vector<std::size_t> order(pts.size());
		std::iota(order.begin(), order.end(), 0);
		std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return key[a] < key[b]; });
		std::vector<std::size_t> out;
		for (auto k : order) out.push_back(row.members[k]);
		return out;
	}

	/** All rows run the same way: along the (axial) mean direction of the rows, taken with a
	 * non-negative east component (northwards for rows exactly north-south). */
	void orientRows(std::vector<std::vector<std::size_t>>& ordered) const
	{
		double c2 = 0, s2 = 0;
		for (const auto& r : ordered)
		{
			if (r.size() < 2) continue;
			const P2 a = m_cands[r.front()].p, b = m_cands[r.back()].p;
			const double len = std::hypot(b.x - a.x, b.y - a.y);
			const double th = std::atan2(b.y - a.y, b.x - a.x);
			c2 += len * std::cos(2 * th);
			s2 += len * std::sin(2 * th);
		}
		const double ref = 0.5 * std::atan2(s2, c2);  // in (-90, 90] degrees
		for (auto& r : ordered)
		{
			if (r.size() < 2) continue;
			const P2 a = m_cands[r.front()].p, b = m_cands[r.back()].p;
			if ((b.x - a.x) * std::cos(ref) + (b.y - a.y) * std::sin(ref) < 0) std::reverse(r.begin(), r.end());
		}
	}

	void checkRow(const std::string& id, const RowData& row, const std::vector<std::size_t>& ordered)
	{
		if (static_cast<int>(ordered.size()) < m_cfg.minLandmarksPerRow)
			problem(
				m_cfg.shortRowPolicy, "row '" + id + "' has " + std::to_string(ordered.size()) + " landmark(s), fewer than " +
										  std::to_string(m_cfg.minLandmarksPerRow) +
										  (ordered.empty() ? std::string() : " (first: " + m_cands[ordered.front()].label + ")"));
		// A landmark far from both its neighbours along the row: a typo in its coordinates puts
		// it kilometres away, on the row's own line, where the distance to the line is small.
		for (std::size_t k = 0; k < ordered.size() && ordered.size() >= 2; ++k)
		{
			double gap = std::numeric_limits<double>::infinity();
			if (k > 0) gap = std::min(gap, distance(m_cands[ordered[k]].p, m_cands[ordered[k - 1]].p));
			if (k + 1 < ordered.size()) gap = std::min(gap, distance(m_cands[ordered[k]].p, m_cands[ordered[k + 1]].p));
			if (gap > kMaxNeighbourGapM)
				problem(
					m_cfg.offRow.policy, m_cands[ordered[k]].label + " is " + metres(gap) +
											 " from its nearest neighbour along row '" + id + "' (threshold " +
											 metres(kMaxNeighbourGapM) + ")");
		}
		const double maxOff = m_cfg.offRow.distance;
		if (maxOff <= 0) return;
		if (row.lines.size() == 1)
		{
			for (auto i : ordered)
			{
				const double d = rows::distanceToPolyline(m_cands[i].p, row.lines.front());
				if (d > maxOff) offRow(id, i, d, "its row line");
			}
			return;
		}
		const auto pts = positions(ordered);
		for (const auto& o : rows::offRowPoints(pts, maxOff)) offRow(id, ordered[o.index], o.distance, "the line fitted through the row");
	}

	void offRow(const std::string& row, std::size_t cand, double d, const std::string& what)
	{
		problem(
			m_cfg.offRow.policy, m_cands[cand].label + " is " + metres(d) + " off " + what + " (row '" + row +
									 "', threshold " + metres(m_cfg.offRow.distance) + ")");
	}

	const Survey& m_survey;
	const SurveyConfig& m_cfg;
	BuildReport& m_report;
	std::vector<PendingPoint> m_points;
	std::vector<PendingLine> m_lines;
	std::vector<Candidate> m_cands;
	std::map<std::string, std::vector<std::vector<P2>>> m_lineOfRow;
	std::map<std::string, RowData> m_rows;
};
}  // namespace

MapGeometry buildMapFromSurvey(const Survey& survey, const SurveyConfig& config, BuildReport* report)
{
	BuildReport local;
	BuildReport& r = report ? *report : local;
	r = BuildReport{};
	r.surveyPath = survey.path;
	r.layerName = survey.layerName;
	r.sourceCrs = survey.sourceCrs;
	r.crsDeclared = survey.crsDeclared;
	r.where = survey.where;
	r.layerFeatures = survey.layerFeatures;
	r.selectedFeatures = survey.selectedFeatures;
	r.skippedGeometries = survey.skippedGeometries;
	for (const auto& w : survey.warnings) r.warnings.push_back("GDAL: " + w);
	return Builder(survey, config, r).run();
}

MapGeometry buildMapFromSurvey(const std::string& surveyPath, const SurveyConfig& config, BuildReport* report)
{
	return buildMapFromSurvey(readSurvey(surveyPath, config.read), config, report);
}

}  // namespace spf
