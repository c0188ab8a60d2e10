#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <set>

#include "libspf/map/SurveyConfig.h"
#include "libspf/map/SurveyMapBuilder.h"
#include "libspf/sim/SurveyExport.h"
#include "libspf/sim/SurveySite.h"
#include "tests/support/TempPath.h"

using namespace spf::sim;

namespace
{
Site siteAt(double lat, double lon, double bearingDeg)
{
	LayoutParams lp;
	lp.origin = {lat, lon, 42.0};
	lp.rowBearingDeg = bearingDeg;
	return siteFromLayout(lp);
}
}  // namespace

TEST_CASE("SurveyExport: WGS84 landmarks at the configured geodetic origin, read back by the map builder", "[sim]")
{
	// Somewhere else than the default origin, rows at an oblique bearing.
	const Site site = siteAt(44.7, 7.9, 35);
	SurveyExportParams p;  // exact survey
	std::mt19937_64 rng(1);
	const auto surveyed = surveyLandmarks(site, p, rng);
	REQUIRE(surveyed.size() == site.landmarks.size());
	const std::string path = spf::test::scratchPath("survey-origin.geojson");
	writeSurveyGeoJson(path, site, surveyed);
	const spf::MapGeometry map = spf::buildMapFromSurvey(path, spf::SurveyConfig{});
	REQUIRE(map.landmarks.size() == site.landmarks.size());
	CHECK(map.rowNames.size() == site.rows.size());
	// The default map's origin is the survey's centroid: the layout's centre, the configured origin.
	CHECK(map.origin.latDeg() == Approx(44.7).margin(1e-8));
	CHECK(map.origin.lonDeg() == Approx(7.9).margin(1e-8));
	CHECK(defaultMapOrigin(path).latDeg() == Approx(44.7).margin(1e-8));
	// Every landmark where it is planted (same frame), with its class.
	for (std::size_t i = 0; i < site.landmarks.size(); ++i)
	{
		const auto& truth = site.landmarks[i];
		double best = 1e9;
		for (const auto& lm : map.landmarks)
			if (lm.cls == truth.cls) best = std::min(best, std::hypot(lm.x - truth.x, lm.y - truth.y));
		CHECK(best < 1e-3);
	}
}

TEST_CASE("SurveyExport: survey noise has the configured spread, removal the configured fraction", "[sim]")
{
	LayoutParams lp;
	lp.rows = 30;
	lp.rowLength = 40;
	const Site site = siteFromLayout(lp);
	SurveyExportParams p;
	p.noiseSigma = 0.05;
	p.removeFraction = 0.3;
	p.removeMiddleOnly = true;
	std::mt19937_64 rng(2);
	const auto surveyed = surveyLandmarks(site, p, rng);
	const std::size_t n = site.landmarks.size();
	CHECK(surveyed.size() == n - static_cast<std::size_t>(std::lround(0.3 * n)));
	double se = 0, sn = 0, me = 0;
	std::set<int> kept;
	for (const auto& s : surveyed)
	{
		const auto& t = site.landmarks[s.landmark];
		se += (s.x - t.x) * (s.x - t.x);
		sn += (s.y - t.y) * (s.y - t.y);
		me += s.x - t.x;
		kept.insert(s.landmark);
	}
	const double m = static_cast<double>(surveyed.size());
	CHECK(std::sqrt(se / m) == Approx(0.05).epsilon(0.05));
	CHECK(std::sqrt(sn / m) == Approx(0.05).epsilon(0.05));
	CHECK(std::abs(me / m) < 0.005);
	// remove_middle_only: each row keeps its first and last landmark (its two end posts).
	for (int r = 0; r < lp.rows; ++r)
	{
		int first = -1, last = -1;
		for (std::size_t i = 0; i < n; ++i)
			if (site.landmarks[i].row == r)
			{
				if (first < 0) first = static_cast<int>(i);
				last = static_cast<int>(i);
			}
		CHECK(kept.count(first) == 1);
		CHECK(kept.count(last) == 1);
	}
}
