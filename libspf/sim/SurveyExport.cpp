#include "libspf/core/AtomicFile.h"
#include "libspf/sim/SurveyExport.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>

#include "libspf/core/Error.h"

namespace spf::sim
{
std::vector<SurveyedLandmark> surveyLandmarks(const Site& site, const SurveyExportParams& p, std::mt19937_64& rng)
{
	const std::size_t n = site.landmarks.size();
	std::vector<char> keep(n, 1);
	if (p.removeFraction > 0)
	{
		// The ends of each row (smallest and largest along-row coordinate) can be protected.
		std::map<int, std::pair<std::size_t, std::size_t>> ends;
		std::map<int, std::pair<double, double>> extent;
		for (std::size_t i = 0; i < n; ++i)
		{
			double s, l;
			site.frame.toRowFrame(site.landmarks[i].x, site.landmarks[i].y, s, l);
			const int r = site.landmarks[i].row;
			auto it = extent.find(r);
			if (it == extent.end())
			{
				extent[r] = {s, s};
				ends[r] = {i, i};
				continue;
			}
			if (s < it->second.first) it->second.first = s, ends[r].first = i;
			if (s > it->second.second) it->second.second = s, ends[r].second = i;
		}
		std::vector<std::size_t> candidates;
		for (std::size_t i = 0; i < n; ++i)
		{
			const auto& e = ends[site.landmarks[i].row];
			if (p.removeMiddleOnly && (i == e.first || i == e.second)) continue;
			candidates.push_back(i);
		}
		std::shuffle(candidates.begin(), candidates.end(), rng);
		const auto count = std::min(candidates.size(), static_cast<std::size_t>(std::lround(p.removeFraction * n)));
		for (std::size_t k = 0; k < count; ++k) keep[candidates[k]] = 0;
	}
	std::normal_distribution<double> n01(0.0, 1.0);
	std::vector<SurveyedLandmark> out;
	for (std::size_t i = 0; i < n; ++i)
	{
		const double ex = n01(rng), ey = n01(rng);	// drawn for all: removal does not shift noise
		if (!keep[i]) continue;
		out.push_back({static_cast<int>(i), site.landmarks[i].x + p.noiseSigma * ex, site.landmarks[i].y + p.noiseSigma * ey});
	}
	return out;
}

void writeSurveyGeoJson(const std::string& path, const Site& site, const std::vector<SurveyedLandmark>& survey)
{
	AtomicFile file(path);
	std::ostream& f = file.stream();
	f << "{\n\"type\": \"FeatureCollection\",\n\"features\": [\n";
	char buf[512];
	for (std::size_t k = 0; k < survey.size(); ++k)
	{
		const PlantedLandmark& lm = site.landmarks[survey[k].landmark];
		const GeodeticPoint g = site.origin.toGeodetic({survey[k].x, survey[k].y, 0.0});
		const std::string& row = site.rows[lm.row].name;
		std::string props;
		if (lm.cls == LandmarkClass::Pole)
			props = "\"row_post_id\": \"" + lm.name + "\", \"feature_name\": \"" + lm.name +
				"\", \"measured_or_calulated\": \"calulated\", \"feature_type\": \"row_post\"";
		else
			props = "\"vine_id\": \"" + lm.name + "\", \"feature_name\": \"" + lm.name + "\", \"vine_vine_row_id\": \"" +
				row + "\", \"measured_or_calulated\": \"measured\", \"feature_type\": \"vine\"";
		// 1e-9 degrees is about 0.1 mm.
		std::snprintf(
			buf, sizeof(buf), "{ \"type\": \"Feature\", \"geometry\": { \"type\": \"Point\", \"coordinates\": [ %.10f, %.10f ] }, ",
			g.lon_deg, g.lat_deg);
		f << buf << "\"properties\": { " << props << " } }" << (k + 1 < survey.size() ? ",\n" : "\n");
	}
	f << "]\n}\n";
	file.commit();
}
}  // namespace spf::sim
