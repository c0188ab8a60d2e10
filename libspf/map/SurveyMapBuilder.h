#pragma once
// Survey -> semantic wall map geometry. See docs/survey.md for the rules:
//  * point features: class and row from attributes (SurveyConfig);
//  * row-line features: one row per (Multi)LineString, a post at every vertex, trunks
//    interpolated within each post-to-post span (rows::trunkOffsetsInSpan);
//  * each row ordered along its own line (the row line if it has exactly one, else its
//    principal axis), all rows oriented the same way, rows in natural order of their ids;
//  * walls join consecutive landmarks of a row: trunk-trunk -> trunk, touching a pole -> pole;
//  * duplicates, short rows and off-row landmarks are warnings or errors per SurveyConfig.

#include <map>
#include <string>
#include <vector>

#include "libspf/geo/SurveyReader.h"
#include "libspf/geometry/MapGeometry.h"
#include "libspf/map/SurveyConfig.h"

namespace spf
{
struct BuildReport
{
	std::string surveyPath;
	std::string layerName;
	std::string sourceCrs;
	bool crsDeclared = false;
	std::size_t pointFeatures = 0, lineFeatures = 0, skippedFeatures = 0;
	std::size_t linePosts = 0, interpolatedTrunks = 0;	//!< landmarks made from row lines
	std::size_t droppedDuplicates = 0;
	std::size_t endAssemblies = 0;	//!< landmarks added at row ends (`row_ends.assembly_length`)
	std::string where;	//!< the survey's attribute filter ("" = none)
	std::size_t layerFeatures = 0, selectedFeatures = 0;  //!< in the layer, selected by `where`
	std::map<std::string, std::size_t> skippedGeometries;  //!< geometry type -> features skipped
	std::vector<std::string> warnings;	//!< every check that failed under a Warn policy
};

MapGeometry buildMapFromSurvey(const std::string& surveyPath, const SurveyConfig& config, BuildReport* report = nullptr);

/** The same, from a survey already read (tests, other front ends). */
MapGeometry buildMapFromSurvey(const Survey& survey, const SurveyConfig& config, BuildReport* report = nullptr);

/** Walls of landmarks already grouped by row and ordered along each row. */
std::vector<Wall> wallsFromOrderedLandmarks(const std::vector<Landmark>& landmarks);

}  // namespace spf
