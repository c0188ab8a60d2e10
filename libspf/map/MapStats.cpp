#include "libspf/map/MapStats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

namespace spf
{
MapStats computeMapStats(const MapGeometry& g)
{
	MapStats s;
	s.origin = g.origin;
	for (const auto& n : g.rowNames) s.rows.push_back({n, 0, 0, 0.0});
	bool first = true;
	for (const auto& l : g.landmarks)
	{
		++s.landmarks[classIndex(l.cls)];
		if (l.row >= 0 && static_cast<std::size_t>(l.row) < s.rows.size()) ++s.rows[l.row].landmarks;
		const auto geo = g.origin.toGeodetic({l.x, l.y, 0.0});
		if (first)
		{
			s.minX = s.maxX = l.x;
			s.minY = s.maxY = l.y;
			s.minLat = s.maxLat = geo.lat_deg;
			s.minLon = s.maxLon = geo.lon_deg;
			first = false;
		}
		s.minX = std::min(s.minX, l.x);
		s.maxX = std::max(s.maxX, l.x);
		s.minY = std::min(s.minY, l.y);
		s.maxY = std::max(s.maxY, l.y);
		s.minLat = std::min(s.minLat, geo.lat_deg);
		s.maxLat = std::max(s.maxLat, geo.lat_deg);
		s.minLon = std::min(s.minLon, geo.lon_deg);
		s.maxLon = std::max(s.maxLon, geo.lon_deg);
	}
	for (const auto& w : g.walls)
	{
		const double len = std::hypot(w.x1 - w.x0, w.y1 - w.y0);
		++s.walls[classIndex(w.cls)];
		s.wallLength[classIndex(w.cls)] += len;
		s.totalWallLength += len;
		if (w.row >= 0 && static_cast<std::size_t>(w.row) < s.rows.size())
		{
			++s.rows[w.row].walls;
			s.rows[w.row].wallLength += len;
		}
	}
	return s;
}

namespace
{
std::string f(const char* fmt, double v)
{
	char buf[64];
	std::snprintf(buf, sizeof buf, fmt, v);
	return buf;
}

}  // namespace

std::string formatMapStats(const MapStats& s)
{
	const auto T = classIndex(LandmarkClass::Trunk), P = classIndex(LandmarkClass::Pole);
	std::ostringstream o;
	o << "rows: " << s.rows.size() << "\n";
	o << "landmarks: " << s.landmarks[T] + s.landmarks[P] << " (trunk " << s.landmarks[T] << ", pole " << s.landmarks[P] << ")\n";
	o << "walls: " << s.walls[T] + s.walls[P] << " (trunk " << s.walls[T] << ", pole " << s.walls[P] << ")\n";
	o << "wall length: " << f("%.3f", s.totalWallLength) << " m (trunk " << f("%.3f", s.wallLength[T]) << " m, pole "
	  << f("%.3f", s.wallLength[P]) << " m)\n";
	o << "extent (local ENU): x " << f("%.3f", s.minX) << " .. " << f("%.3f", s.maxX) << " m, y " << f("%.3f", s.minY)
	  << " .. " << f("%.3f", s.maxY) << " m (" << f("%.3f", s.maxX - s.minX) << " x " << f("%.3f", s.maxY - s.minY) << " m)\n";
	o << "extent (WGS84): lat " << f("%.8f", s.minLat) << " .. " << f("%.8f", s.maxLat) << ", lon " << f("%.8f", s.minLon)
	  << " .. " << f("%.8f", s.maxLon) << "\n";
	o << "origin: lat " << f("%.9f", s.origin.latDeg()) << ", lon " << f("%.9f", s.origin.lonDeg()) << ", height "
	  << f("%.3f", s.origin.heightM()) << " m\n";
	for (const auto& r : s.rows)
		o << "  row " << r.name << ": " << r.landmarks << " landmarks, " << r.walls << " walls, " << f("%.3f", r.wallLength) << " m\n";
	return o.str();
}

std::string formatMapStatsJson(const MapStats& s)
{
	const auto T = classIndex(LandmarkClass::Trunk), P = classIndex(LandmarkClass::Pole);
	auto byClass = [&](const auto& v) { return nlohmann::json{{"trunk", v[T]}, {"pole", v[P]}}; };
	nlohmann::json rows = nlohmann::json::array();
	for (const auto& r : s.rows)
		rows.push_back({{"name", r.name}, {"landmarks", r.landmarks}, {"walls", r.walls}, {"wall_length_m", r.wallLength}});
	const nlohmann::json j = {
		{"rows", s.rows.size()},
		{"landmarks", byClass(s.landmarks)},
		{"walls", byClass(s.walls)},
		{"wall_length_m", byClass(s.wallLength)},
		{"total_wall_length_m", s.totalWallLength},
		{"extent_local_m", {{"min_x", s.minX}, {"max_x", s.maxX}, {"min_y", s.minY}, {"max_y", s.maxY}}},
		{"extent_wgs84_deg", {{"min_lat", s.minLat}, {"max_lat", s.maxLat}, {"min_lon", s.minLon}, {"max_lon", s.maxLon}}},
		{"origin", {{"lat", s.origin.latDeg()}, {"lon", s.origin.lonDeg()}, {"height", s.origin.heightM()}}},
		{"row_list", rows}};
	// Row names come from the survey as bytes: invalid UTF-8 is shown as U+FFFD, not an exception.
	return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace spf
