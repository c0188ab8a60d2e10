#pragma once
// Bridges between the simulator and the survey map builder (libspf/map/SurveyMapBuilder.h):
// a simulated world from a real survey, and the local frame a default `spf map build` gives
// the survey the simulator writes (its ground truth is written in that frame).

#include <string>

#include "libspf/geo/GeoOrigin.h"
#include "libspf/sim/Site.h"

namespace spf::sim
{
/** The site of any survey the map builder reads; `configPath` "" = the built-in defaults
 * (the Riseholme schema). Landmarks are placed where the survey says. */
Site siteFromSurvey(const std::string& surveyPath, const std::string& configPath);

/** The origin `spf map build SURVEY` (default configuration) chooses for a survey. */
GeoOrigin defaultMapOrigin(const std::string& surveyPath);
}  // namespace spf::sim
