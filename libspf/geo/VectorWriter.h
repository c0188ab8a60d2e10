#pragma once
// Writes point and line features with attributes to any OGR vector format (GeoJSON,
// GeoPackage, Shapefile, CSV, ...). Used for the map export, and to produce survey files in
// the formats and CRSs the reader accepts. Every GDAL failure is an spf::Error.

#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace spf
{
/** A field value; std::monostate writes a null. */
using FieldValue = std::variant<std::monostate, std::string, long long, double>;

struct VectorField
{
	enum class Type
	{
		String,
		Integer,
		Real
	};
	std::string name;
	Type type = Type::String;
};

struct VectorFeatureOut
{
	/** Coordinates in the layer CRS's traditional GIS order (lon/lat, easting/northing). */
	std::vector<std::pair<double, double>> xy;
	bool line = false;	//!< LineString (else Point: xy has one element)
	std::vector<FieldValue> values;	 //!< one per VectorLayerSpec::fields, same order
};

struct VectorLayerSpec
{
	std::string driver = "GeoJSON";	 //!< OGR short driver name
	std::string crs = "EPSG:4326";	//!< any OSR user input; empty: no CRS written
	std::string layerName = "features";
	std::vector<std::string> layerOptions;	//!< "KEY=VALUE" layer creation options
	std::vector<VectorField> fields;
};

/** Creates (replacing) `path` with one layer holding `features`. */
void writeVectorFile(const std::string& path, const VectorLayerSpec& spec, const std::vector<VectorFeatureOut>& features);

}  // namespace spf
