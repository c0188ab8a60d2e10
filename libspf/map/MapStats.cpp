#include "libspf/map/MapStats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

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

std::string jsonString(const std::string& s)
{
	std::string out = "\"";
	for (const char c : s)
	{
		if (c == '"' || c == '\\')
			out += std::string("\\") + c;
		else if (static_cast<unsigned char>(c) < 0x20)
		{
			char buf[8];
			std::snprintf(buf, sizeof buf, "\\u%04x", c);
			out += buf;
		}
		else
			out += c;
	}
	return out + "\"";
}

/** {"trunk": a, "pole": b} from a per-class array (background has no landmarks/walls). */
template <typename T>
std::string byClassJson(const std::array<T, kNumClasses>& v, const char* fmt)
{
	return std::string("{\"trunk\": ") + f(fmt, static_cast<double>(v[classIndex(LandmarkClass::Trunk)])) +
		   ", \"pole\": " + f(fmt, static_cast<double>(v[classIndex(LandmarkClass::Pole)])) + "}";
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
	std::ostringstream o;
	o << "{\n  \"rows\": " << s.rows.size() << ",\n";
	o << "  \"landmarks\": " << byClassJson(s.landmarks, "%.0f") << ",\n";
	o << "  \"walls\": " << byClassJson(s.walls, "%.0f") << ",\n";
	o << "  \"wall_length_m\": " << byClassJson(s.wallLength, "%.6f") << ",\n";
	o << "  \"total_wall_length_m\": " << f("%.6f", s.totalWallLength) << ",\n";
	o << "  \"extent_local_m\": {\"min_x\": " << f("%.6f", s.minX) << ", \"max_x\": " << f("%.6f", s.maxX)
	  << ", \"min_y\": " << f("%.6f", s.minY) << ", \"max_y\": " << f("%.6f", s.maxY) << "},\n";
	o << "  \"extent_wgs84_deg\": {\"min_lat\": " << f("%.9f", s.minLat) << ", \"max_lat\": " << f("%.9f", s.maxLat)
	  << ", \"min_lon\": " << f("%.9f", s.minLon) << ", \"max_lon\": " << f("%.9f", s.maxLon) << "},\n";
	o << "  \"origin\": {\"lat\": " << f("%.10f", s.origin.latDeg()) << ", \"lon\": " << f("%.10f", s.origin.lonDeg())
	  << ", \"height\": " << f("%.4f", s.origin.heightM()) << "},\n";
	o << "  \"row_list\": [";
	for (std::size_t i = 0; i < s.rows.size(); ++i)
	{
		const auto& r = s.rows[i];
		o << (i ? ",\n    " : "\n    ") << "{\"name\": " << jsonString(r.name) << ", \"landmarks\": " << r.landmarks
		  << ", \"walls\": " << r.walls << ", \"wall_length_m\": " << f("%.6f", r.wallLength) << "}";
	}
	o << (s.rows.empty() ? "]\n}\n" : "\n  ]\n}\n");
	return o.str();
}

}  // namespace spf
