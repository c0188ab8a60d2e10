#include "libspf/map/MapExport.h"

#include <cmath>

#include "libspf/core/Error.h"
#include "libspf/geo/VectorWriter.h"

namespace spf
{
void exportMapGeoJson(const MapGeometry& g, const std::string& path, const MapExportOptions& options)
{
	VectorLayerSpec spec;
	spec.driver = "GeoJSON";
	spec.crs = "EPSG:4326";
	spec.layerName = "semantic_walls";
	using T = VectorField::Type;
	spec.fields = {{"kind", T::String},		 {"class", T::String},		{"row", T::String}, {"row_index", T::Integer},
				   {"wall_index", T::Integer}, {"length_m", T::Real}, {"id", T::String}};
	auto rowName = [&](int r) {
		if (r < 0 || static_cast<std::size_t>(r) >= g.rowNames.size())
			throw Error(path + ": map has a wall or landmark in row " + std::to_string(r) + " of " + std::to_string(g.rowNames.size()));
		return g.rowNames[r];
	};
	auto lonLat = [&](double x, double y) {
		const auto p = g.origin.toGeodetic({x, y, 0.0});
		return std::make_pair(p.lon_deg, p.lat_deg);
	};

	std::vector<VectorFeatureOut> out;
	for (std::size_t i = 0; i < g.walls.size(); ++i)
	{
		const Wall& w = g.walls[i];
		VectorFeatureOut f;
		f.line = true;
		f.xy = {lonLat(w.x0, w.y0), lonLat(w.x1, w.y1)};
		f.values = {std::string("wall"), std::string(className(w.cls)), rowName(w.row), static_cast<long long>(w.row),
					static_cast<long long>(i), std::hypot(w.x1 - w.x0, w.y1 - w.y0), std::monostate{}};
		out.push_back(std::move(f));
	}
	if (options.landmarks)
		for (const Landmark& l : g.landmarks)
		{
			VectorFeatureOut f;
			f.xy = {lonLat(l.x, l.y)};
			f.values = {std::string("landmark"), std::string(className(l.cls)), rowName(l.row), static_cast<long long>(l.row),
						std::monostate{}, std::monostate{}, l.id};
			out.push_back(std::move(f));
		}
	writeVectorFile(path, spec, out);
}

}  // namespace spf
