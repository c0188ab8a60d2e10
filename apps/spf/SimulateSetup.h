#pragma once
// What `spf simulate` and `spf bench simulate` share: the world's site from --survey,
// --layout or the scenario's own layout, and the allocator settings the image-heavy frames
// need (so the benchmark times what users run).

#include <malloc.h>

#include <string>

#include "libspf/core/Error.h"
#include "libspf/sim/Scenario.h"
#include "libspf/sim/Site.h"
#include "libspf/sim/SurveySite.h"

namespace spf::cli
{
/** The site to simulate: a survey if given, else a layout (--layout, or the scenario's). `from`
 * gets a description for messages. */
inline sim::Site simulationSite(
	const sim::Scenario& sc, const std::string& survey, const std::string& surveyConfig, const std::string& layout,
	std::string& from)
{
	if (!survey.empty())
	{
		from = "survey " + survey;
		return sim::siteFromSurvey(survey, surveyConfig);
	}
	const std::string file = !layout.empty() ? layout : sc.layoutFile;
	if (file.empty()) throw Error(sc.path + ": names no layout; give --layout PARAMS.yaml or --survey SURVEY");
	if (layout.empty() && !sim::isLayoutFile(file))	 // the scenario's layout is a survey
	{
		from = "survey " + file;
		return sim::siteFromSurvey(file, "");
	}
	from = "layout " + file;
	return sim::siteFromLayout(sim::loadLayoutParams(file));
}

/** Every camera frame allocates a few megabytes of images and label fields: keep such blocks
 * in the heap instead of mapping and unmapping them each frame (page faults dominated the
 * system time). */
inline void keepImageBuffersInHeap()
{
	mallopt(M_MMAP_THRESHOLD, 64 << 20);
	mallopt(M_TRIM_THRESHOLD, 256 << 20);
}
}  // namespace spf::cli
