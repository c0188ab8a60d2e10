#pragma once
// The landmarks as an RTK survey would deliver them: a GeoJSON FeatureCollection of WGS84
// points in the Riseholme schema (feature_type vine / row_post, vine_vine_row_id, row_post_id,
// feature_name, vine_id), so that `spf map build` reads it with its default configuration.
// Optional survey noise and landmarks left out of the survey (stress tests of the map).

#include <random>
#include <string>
#include <vector>

#include "libspf/sim/Scenario.h"
#include "libspf/sim/Site.h"

namespace spf::sim
{
struct SurveyedLandmark
{
	int landmark = 0;  //!< Site::landmarks index
	double x = 0, y = 0;  //!< surveyed (noisy) local position [m]
};

/** Picks and perturbs the surveyed landmarks (order: as in the site). */
std::vector<SurveyedLandmark> surveyLandmarks(const Site& site, const SurveyExportParams& p, std::mt19937_64& rng);

/** Writes the GeoJSON; throws spf::Error if the file cannot be written. */
void writeSurveyGeoJson(const std::string& path, const Site& site, const std::vector<SurveyedLandmark>& survey);
}  // namespace spf::sim
