#include "libspf/sim/Site.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "libspf/core/Error.h"
#include "libspf/core/YamlSection.h"

namespace spf::sim
{
bool isLayoutFile(const std::string& path)
{
	const std::string ext = std::filesystem::path(path).extension().string();
	return ext == ".yaml" || ext == ".yml";
}

LayoutParams loadLayoutParams(const std::string& yamlPath)
{
	LayoutParams p;
	YamlSection y = YamlSection::fromFile(yamlPath);
	p.rows = y.getInt("rows", p.rows);
	p.rowLength = y.getDouble("row_length", p.rowLength);
	p.rowSpacing = y.getDouble("row_spacing", p.rowSpacing);
	p.vineSpacing = y.getDouble("vine_spacing", p.vineSpacing);
	p.postEvery = y.getInt("post_every", p.postEvery);
	p.rowBearingDeg = y.getDouble("row_bearing_deg", p.rowBearingDeg);
	p.curvature = y.getDouble("curvature", p.curvature);
	YamlSection o = y.section("origin");
	p.origin.lat_deg = o.getDouble("lat", p.origin.lat_deg);
	p.origin.lon_deg = o.getDouble("lon", p.origin.lon_deg);
	p.origin.height_m = o.getDouble("height", p.origin.height_m);
	o.finish();
	y.finish();
	if (p.rows < 1) throw Error(yamlPath + ": 'rows' must be at least 1");
	if (p.rowLength <= 0 || p.rowSpacing <= 0 || p.vineSpacing <= 0)
		throw Error(yamlPath + ": row_length, row_spacing and vine_spacing must be positive");
	if (p.vineSpacing > p.rowLength) throw Error(yamlPath + ": vine_spacing exceeds row_length");
	if (p.postEvery < 1) throw Error(yamlPath + ": 'post_every' must be at least 1");
	if (std::abs(p.curvature) * p.rowLength > 0.5)
		throw Error(yamlPath + ": 'curvature' too large for 'slight' row curvature (|k| L <= 0.5)");
	if (std::abs(p.origin.lat_deg) > 89 || std::abs(p.origin.lon_deg) > 180)
		throw Error(yamlPath + ": origin lat/lon out of range");
	return p;
}

void RowFrame::toLocal(double s, double l, double& x, double& y) const
{
	const double lat = l + 0.5 * curvature * s * s;
	x = ox + s * ux + lat * nx;
	y = oy + s * uy + lat * ny;
}

double RowFrame::heading(double s, double l, double ds, double dl) const
{
	// d p = u ds + n (dl + curvature s ds)
	const double lat = dl + curvature * s * ds;
	return std::atan2(ds * uy + lat * ny, ds * ux + lat * nx);
}

void RowFrame::toRowFrame(double x, double y, double& s, double& l) const
{
	const double dx = x - ox, dy = y - oy;
	const double a = dx * ux + dy * uy, b = dx * nx + dy * ny;
	// u and n are orthonormal, so s = a exactly and l = b - k s^2/2.
	s = a;
	l = b - 0.5 * curvature * s * s;
}

namespace
{
std::string rowName(int i) { return "row_" + std::to_string(i + 1); }

std::string vineName(int row, int vine)
{
	char buf[32];
	std::snprintf(buf, sizeof(buf), "ROW%02dVINE%02d", row + 1, vine);
	return buf;
}
}  // namespace

Site siteFromLayout(const LayoutParams& p)
{
	Site site;
	const double b = p.rowBearingDeg * M_PI / 180.0;
	site.frame.ux = std::sin(b);
	site.frame.uy = std::cos(b);
	// n: to the right of the row direction, so rows are numbered left to right looking along u.
	site.frame.nx = std::cos(b);
	site.frame.ny = -std::sin(b);
	site.frame.curvature = p.curvature;

	const int gaps = std::max(1, static_cast<int>(std::lround(p.rowLength / p.vineSpacing)));
	const double pitch = p.rowLength / gaps;
	const double half = 0.5 * p.rowLength;
	for (int r = 0; r < p.rows; ++r)
	{
		RowLine row;
		row.name = rowName(r);
		row.l = (r - 0.5 * (p.rows - 1)) * p.rowSpacing;
		row.sBegin = -half;
		row.sEnd = half;
		site.rows.push_back(row);
		int vines = 0, posts = 0;
		for (int k = 0; k <= gaps; ++k)
		{
			PlantedLandmark lm;
			const double s = -half + k * pitch;
			site.frame.toLocal(s, row.l, lm.x, lm.y);
			lm.row = r;
			const bool post = (k % (p.postEvery + 1) == 0) || k == gaps;
			lm.cls = post ? LandmarkClass::Pole : LandmarkClass::Trunk;
			if (post)
			{
				lm.numberInRow = posts;
				lm.name = row.name + "_post_" + std::to_string(posts++);
			}
			else
			{
				lm.numberInRow = ++vines;
				lm.name = vineName(r, vines);
			}
			site.landmarks.push_back(lm);
		}
	}
	// Centre the frame on the landmarks' centroid (matters only with curvature).
	double cx = 0, cy = 0;
	for (const auto& lm : site.landmarks) cx += lm.x, cy += lm.y;
	cx /= site.landmarks.size();
	cy /= site.landmarks.size();
	for (auto& lm : site.landmarks) lm.x -= cx, lm.y -= cy;
	site.frame.ox -= cx;
	site.frame.oy -= cy;
	site.origin = GeoOrigin(p.origin.lat_deg, p.origin.lon_deg, p.origin.height_m);
	return site;
}

namespace
{
using RowMembers = std::map<int, std::vector<const Landmark*>>;	 // map row -> its landmarks

/** The common row direction: the principal axis of the landmarks' scatter about their own
 * row's centroid, pooled over the rows; origin at the centroid of all landmarks. */
RowFrame surveyRowFrame(const MapGeometry& map, const RowMembers& byRow)
{
	double sxx = 0, sxy = 0, syy = 0;
	double mx = 0, my = 0;
	for (const auto& lm : map.landmarks) mx += lm.x, my += lm.y;
	mx /= map.landmarks.size();
	my /= map.landmarks.size();
	for (const auto& [row, lms] : byRow)
	{
		double rx = 0, ry = 0;
		for (const auto* lm : lms) rx += lm->x, ry += lm->y;
		rx /= lms.size();
		ry /= lms.size();
		for (const auto* lm : lms)
		{
			const double dx = lm->x - rx, dy = lm->y - ry;
			sxx += dx * dx, sxy += dx * dy, syy += dy * dy;
		}
	}
	const double angle = 0.5 * std::atan2(2 * sxy, sxx - syy);
	RowFrame f;
	f.ux = std::cos(angle);
	f.uy = std::sin(angle);
	f.nx = f.uy;
	f.ny = -f.ux;
	f.ox = mx;
	f.oy = my;
	return f;
}

/** A surveyed row as a line of the row frame (mean offset, extent along), with its map row. */
struct SurveyedRow
{
	int mapRow;
	RowLine line;
};

/** The rows sorted by their offset across the frame (left to right), named in that order. */
std::vector<SurveyedRow> rowLines(const RowMembers& byRow, const RowFrame& frame)
{
	std::vector<SurveyedRow> rows;
	for (const auto& [row, lms] : byRow)
	{
		SurveyedRow st{row, {}};
		double lsum = 0, smin = 1e300, smax = -1e300;
		for (const auto* lm : lms)
		{
			double s, l;
			frame.toRowFrame(lm->x, lm->y, s, l);
			lsum += l;
			smin = std::min(smin, s);
			smax = std::max(smax, s);
		}
		st.line.l = lsum / lms.size();
		st.line.sBegin = smin;
		st.line.sEnd = smax;
		rows.push_back(st);
	}
	std::sort(rows.begin(), rows.end(), [](const SurveyedRow& a, const SurveyedRow& b) { return a.line.l < b.line.l; });
	// Names follow the Riseholme schema whatever the source survey used, so the survey the
	// simulator writes is read back by the default survey configuration.
	for (std::size_t i = 0; i < rows.size(); ++i) rows[i].line.name = rowName(static_cast<int>(i));
	return rows;
}

/** The map's landmarks in their sorted rows, numbered and named as siteFromLayout does. */
void plantSurveyedLandmarks(const MapGeometry& map, const std::map<int, int>& rowIndex, Site& site)
{
	std::map<std::pair<int, int>, int> counts;
	for (const auto& lm : map.landmarks)
	{
		PlantedLandmark p;
		p.x = lm.x;
		p.y = lm.y;
		p.cls = lm.cls;
		p.row = rowIndex.at(lm.row);
		int& n = counts[{p.row, static_cast<int>(lm.cls)}];
		p.numberInRow = (lm.cls == LandmarkClass::Pole) ? n++ : ++n;
		p.name = (lm.cls == LandmarkClass::Pole) ? site.rows[p.row].name + "_post_" + std::to_string(p.numberInRow)
												 : vineName(p.row, p.numberInRow);
		site.landmarks.push_back(p);
	}
}
}  // namespace

Site siteFromGeometry(const MapGeometry& map)
{
	if (map.landmarks.size() < 2) throw Error("simulator: the surveyed map has fewer than 2 landmarks");
	Site site;
	site.origin = map.origin;
	RowMembers byRow;
	for (const auto& lm : map.landmarks) byRow[lm.row].push_back(&lm);
	site.frame = surveyRowFrame(map, byRow);
	std::map<int, int> rowIndex;  // map row -> site row
	for (const SurveyedRow& r : rowLines(byRow, site.frame))
	{
		rowIndex[r.mapRow] = static_cast<int>(site.rows.size());
		site.rows.push_back(r.line);
	}
	plantSurveyedLandmarks(map, rowIndex, site);
	return site;
}
}  // namespace spf::sim
