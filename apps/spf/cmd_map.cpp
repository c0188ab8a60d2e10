// `spf map build | info | export`: survey -> semantic wall map file, its summary, and its
// walls as GeoJSON for checking in a GIS. See docs/survey.md.

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "CommandRegistry.h"
#include "MapInput.h"
#include "libspf/core/Error.h"
#include "libspf/map/CSemanticWallMap.h"
#include "libspf/map/MapExport.h"
#include "libspf/map/MapStats.h"
#include "libspf/map/SurveyMapBuilder.h"

namespace
{
/** --origin as the survey configuration's origin. */
spf::GeodeticPoint parseOrigin(const std::string& text)
{
	const spf::GeoOrigin o = spf::cli::parseOrigin(text);
	return {o.latDeg(), o.lonDeg(), o.heightM()};
}

spf::MapGeometry loadGeometry(const std::string& path) { return spf::CSemanticWallMap::loadFromFile(path)->geometry(); }

struct BuildArgs
{
	std::string survey, output, config, origin, where, otherGeometries;
	bool strict = false;
};

void runBuild(const BuildArgs& a)
{
	spf::SurveyConfig cfg = a.config.empty() ? spf::SurveyConfig{} : spf::loadSurveyConfig(a.config);
	if (!a.origin.empty()) cfg.origin = parseOrigin(a.origin);
	if (!a.where.empty()) cfg.read.where = a.where;
	if (!a.otherGeometries.empty())
	{
		if (a.otherGeometries != "skip" && a.otherGeometries != "error")
			throw spf::Error("--other-geometries '" + a.otherGeometries + "': expected skip or error");
		cfg.read.skipOtherGeometries = a.otherGeometries == "skip";
	}
	if (a.strict) cfg.makeStrict();

	std::fprintf(stderr, "reading survey %s\n", a.survey.c_str());
	spf::BuildReport report;
	const spf::MapGeometry g = spf::buildMapFromSurvey(a.survey, cfg, &report);
	for (const auto& w : report.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());

	spf::CSemanticWallMap map;
	map.setGeometry(g);
	map.saveToFile(a.output);

	std::printf("survey: %s (layer '%s', CRS %s%s)\n", a.survey.c_str(), report.layerName.c_str(), report.sourceCrs.c_str(),
				report.crsDeclared ? "" : ", assumed");
	std::printf(
		"features: %zu points, %zu row lines (%zu posts, %zu interpolated trunks), %zu skipped, %zu duplicates dropped\n",
		report.pointFeatures, report.lineFeatures, report.linePosts, report.interpolatedTrunks, report.skippedFeatures,
		report.droppedDuplicates);
	if (!report.where.empty())
		std::printf("where: \"%s\" selected %zu of %zu features\n", report.where.c_str(), report.selectedFeatures,
					report.layerFeatures);
	if (report.endAssemblies > 0)
		std::printf("row ends: %zu end-assembly landmarks added, %.2f m beyond the outermost landmark of each row (row_ends.assembly_length)\n",
					report.endAssemblies, cfg.endAssemblyLength);
	std::string skipped;
	for (const auto& [type, n] : report.skippedGeometries)
		skipped += (skipped.empty() ? "" : ", ") + std::to_string(n) + " " + type;
	if (!skipped.empty()) std::printf("skipped geometries (other_geometries: skip): %s\n", skipped.c_str());
	std::printf("warnings: %zu\n", report.warnings.size());
	std::fputs(spf::formatMapStats(spf::computeMapStats(g)).c_str(), stdout);
	std::printf("wrote %s\n", a.output.c_str());
}

void setupMapCommands(CLI::App& app)
{
	auto* map = app.add_subcommand("map", "Semantic wall maps: build from a survey, inspect, export");
	map->require_subcommand(1);

	auto build = std::make_shared<BuildArgs>();
	auto* b = map->add_subcommand("build", "Build a semantic wall map from an RTK survey (docs/survey.md)");
	b->add_option("survey", build->survey, "Survey file (GeoJSON, GeoPackage, Shapefile, CSV, ...)")->required();
	b->add_option("-o,--output", build->output, "Map file to write")->required();
	b->add_option("--config", build->config, "Survey configuration YAML (default: the Riseholme schema, cfg/survey/riseholme.yaml)");
	b->add_option("--origin", build->origin, "Origin of the local frame: lat,lon[,height] (default: survey centroid)");
	b->add_option("--where", build->where,
		"OGR attribute filter selecting the survey's features, e.g. \"type='row'\" (overrides the config's where)");
	b->add_option("--other-geometries", build->otherGeometries,
		"Features that are neither points nor lines (blocks, buildings): skip (counted) or error (default: the config's, error)");
	b->add_flag("--strict", build->strict, "Treat every validation warning as an error");
	b->callback([build] { runBuild(*build); });

	auto infoPath = std::make_shared<std::string>();
	auto infoJson = std::make_shared<bool>(false);
	auto* i = map->add_subcommand("info", "Rows, landmarks, walls, lengths, extent and origin of a map");
	i->add_option("map", *infoPath, "Map file")->required();
	i->add_flag("--json", *infoJson, "Print JSON instead of text");
	i->callback([infoPath, infoJson] {
		const auto stats = spf::computeMapStats(loadGeometry(*infoPath));
		std::fputs((*infoJson ? spf::formatMapStatsJson(stats) : spf::formatMapStats(stats)).c_str(), stdout);
	});

	struct ExportArgs
	{
		std::string map, output;
		bool landmarks = false;
	};
	auto ex = std::make_shared<ExportArgs>();
	auto* e = map->add_subcommand("export", "Export the walls (and landmarks) as WGS84 GeoJSON");
	e->add_option("map", ex->map, "Map file")->required();
	e->add_option("-o,--output", ex->output, "GeoJSON file to write")->required();
	e->add_flag("--landmarks", ex->landmarks, "Also write the landmarks as Points");
	e->callback([ex] {
		const auto g = loadGeometry(ex->map);
		spf::exportMapGeoJson(g, ex->output, {ex->landmarks});
		std::printf(
			"wrote %s: %zu walls%s\n", ex->output.c_str(), g.walls.size(),
			ex->landmarks ? (", " + std::to_string(g.landmarks.size()) + " landmarks").c_str() : "");
	});
}
}  // namespace

SPF_REGISTER_COMMANDS(setupMapCommands)
