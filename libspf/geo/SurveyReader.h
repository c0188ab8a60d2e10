#pragma once
// Reads an RTK survey (GeoJSON, GeoPackage, Shapefile, CSV with lon/lat or WKT columns,
// or anything else OGR opens) into WGS84 geodetic coordinates plus the features' attributes.
// Sources in any CRS are transformed to WGS84; sources without a CRS are WGS84 lon/lat
// (RFC 7946) unless SurveyReadOptions::assumedCrs says otherwise.
// Every problem is an spf::Error naming the file, the feature (FID and name) and the reason.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "libspf/geo/GeoOrigin.h"

namespace spf
{
struct SurveyReadOptions
{
	/** Layer to read; empty: the file must have exactly one non-empty layer, or the first
	 * layer is taken when all others are empty. */
	std::string layer;
	/** Attribute used to name features in messages (besides the FID); empty: none. */
	std::string nameAttribute = "feature_name";
	/** CSV only: candidate column names (case-insensitive, OGR's X/Y/GEOM_POSSIBLE_NAMES). */
	std::vector<std::string> csvXColumns = {"lon", "longitude", "x", "lng", "easting"};
	std::vector<std::string> csvYColumns = {"lat", "latitude", "y", "northing"};
	std::vector<std::string> csvGeometryColumns = {"wkt", "geometry", "geom", "the_geom"};
	/** CRS of sources that declare none, as any OSR user input ("EPSG:32630", WKT, PROJ).
	 * Empty: WGS84 lon/lat. Sources that declare a CRS always use their own. */
	std::string assumedCrs;
	/** OGR attribute filter (an SQL WHERE clause, e.g. "type = 'row'"); empty: every feature. */
	std::string where;
	/** Features of other geometry types than (Multi)Point / (Multi)LineString (blocks,
	 * buildings, ...): true skips and counts them per type, false is an error. */
	bool skipOtherGeometries = false;
};

/** One survey feature. Points and MultiPoints give `kind == Points` (one part per point);
 * LineStrings and MultiLineStrings give `kind == Lines` (one part per line). */
struct SurveyFeature
{
	enum class Kind
	{
		Points,
		Lines
	};
	std::int64_t fid = -1;
	std::string name;  //!< value of SurveyReadOptions::nameAttribute, if present
	Kind kind = Kind::Points;
	bool hasHeight = false;	 //!< geometry has z (ellipsoidal height after transformation)
	std::vector<std::vector<GeodeticPoint>> parts;
	/** Non-null attribute values, as text (OGR's string rendering of the field). */
	std::map<std::string, std::string> attributes;

	/** "feature FID 12 (ROW01VINE01)" — for messages. */
	std::string label() const;
	/** Value of an attribute, or nullopt if absent/null. */
	std::optional<std::string> attribute(const std::string& key) const;
};

struct Survey
{
	std::string path;
	std::string layerName;
	std::string sourceCrs;	//!< name of the source CRS ("WGS 84", "WGS 84 / UTM zone 30N", ...)
	bool crsDeclared = false;  //!< false: the source had no CRS (assumed)
	std::vector<SurveyFeature> features;
	std::vector<std::string> warnings;	//!< GDAL warnings met while reading
	std::string where;	//!< the attribute filter applied ("" = none)
	std::size_t layerFeatures = 0;	//!< features in the layer, before the filter
	std::size_t selectedFeatures = 0;  //!< features the filter selected
	std::map<std::string, std::size_t> skippedGeometries;  //!< OGR geometry type name -> features skipped

	/** Value of a mandatory attribute; throws spf::Error "<path>: <feature>: missing
	 * attribute '<key>'" when absent. */
	const std::string& requireAttribute(const SurveyFeature& f, const std::string& key) const;
	/** spf::Error "<path>: <feature>: <reason>". */
	[[noreturn]] void fail(const SurveyFeature& f, const std::string& reason) const;
};

/** Reads the whole survey. Throws spf::Error for: unreadable file, no/ambiguous layer, an
 * invalid `where` filter, no features (none selected, or all of skipped geometry types), unknown or untransformable CRS, features without coordinates, non-finite
 * coordinates, unsupported geometry types, and any GDAL failure met while reading. */
Survey readSurvey(const std::string& path, const SurveyReadOptions& options = {});

}  // namespace spf
