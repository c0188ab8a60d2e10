#include <catch2/catch.hpp>

#include <mrpt/config/CConfigFile.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/io/CMemoryStream.h>
#include <mrpt/maps/CMultiMetricMap.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/opengl/CPointCloud.h>
#include <mrpt/opengl/CSetOfLines.h>
#include <mrpt/opengl/CSetOfObjects.h>
#include <mrpt/serialization/CArchive.h>

#include <sys/resource.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "libspf/core/Error.h"
#include "libspf/map/CSemanticWallMap.h"
#include "libspf/map/SyntheticVineyard.h"
#include "../support/Errors.h"
#include "tests/support/TempPath.h"
#include "LegacyMapFormat.h"

using spf::CObservationSemanticScan;
using spf::CSemanticWallMap;
using spf::LandmarkClass;
using spf::MapGeometry;
using mrpt::poses::CPose2D;

namespace fs = std::filesystem;

namespace
{
std::string tempPath(const std::string& name)
{
	const fs::path dir = spf::test::scratchDir() / "test_tmp" / "map";
	fs::create_directories(dir);
	return (dir / name).string();
}

MapGeometry sampleGeometry()
{
	spf::SyntheticVineyardSpec spec = spf::riseholmeLikeSpec();
	spec.rows = 3;
	spec.origin = spf::GeoOrigin(53.26812345678, -0.52456789012, 47.25);
	MapGeometry g = spf::makeSyntheticVineyard(spec);
	g.landmarks[1].id = "odd id, with comma";
	return g;
}

spf::TSemanticLikelihoodOptions sampleOptions()
{
	spf::TSemanticLikelihoodOptions o;
	o.sigma_obs = 0.08;
	o.lambda_h = 3.5;
	o.weight_trunk = 0.55;
	o.use_background = false;
	o.gps_sigma = 1.25;
	o.adaptive_alpha = false;
	o.static_alpha = 0.35;
	o.gps_outlier_k = 3.5;
	o.obs_scale = 1.5;
	return o;
}

/** The object (a map, a sensory frame) as MRPT serializes it (object header, version, data, end flag). */
std::vector<unsigned char> serializedBytes(const mrpt::serialization::CSerializable& object)
{
	mrpt::io::CMemoryStream buf;
	auto out = mrpt::serialization::archiveFrom(buf);
	out << object;
	const auto* p = static_cast<const unsigned char*>(buf.getRawBufferData());
	return {p, p + buf.getTotalBytesCount()};
}

mrpt::serialization::CSerializable::Ptr deserialize(std::vector<unsigned char> bytes)
{
	mrpt::io::CMemoryStream buf;
	buf.assignMemoryNotOwn(bytes.data(), bytes.size());
	auto in = mrpt::serialization::archiveFrom(buf);
	return in.ReadObject();
}

using spf::test::kMapVersionByte;

void requireSameGeometry(const MapGeometry& a, const MapGeometry& b)
{
	CHECK(a.origin == b.origin);
	CHECK(a.rowNames == b.rowNames);
	REQUIRE(a.landmarks.size() == b.landmarks.size());
	for (std::size_t i = 0; i < a.landmarks.size(); ++i)
	{
		const auto &p = a.landmarks[i], &q = b.landmarks[i];
		CHECK((p.x == q.x && p.y == q.y && p.cls == q.cls && p.row == q.row && p.id == q.id));
	}
	REQUIRE(a.walls.size() == b.walls.size());
	for (std::size_t i = 0; i < a.walls.size(); ++i)
	{
		const auto &p = a.walls[i], &q = b.walls[i];
		CHECK((p.x0 == q.x0 && p.y0 == q.y0 && p.x1 == q.x1 && p.y1 == q.y1 && p.cls == q.cls &&
			   p.row == q.row));
	}
}

CObservationSemanticScan sampleScan(const spf::GeoOrigin& origin)
{
	CObservationSemanticScan s;
	s.timestamp = mrpt::Clock::fromDouble(1.0e9);
	// From the middle of the first corridor (y = 1.25), looking at rows 0 and 1.
	for (int i = 0; i < 90; ++i)
	{
		const float bearing = float(-M_PI + i * 2 * M_PI / 90);
		s.beams.push_back({float(1.25 / std::max(0.3, std::abs(std::sin(double(bearing))))), bearing,
						   static_cast<LandmarkClass>(i % 3)});
	}
	s.hasGps = true;
	s.gps = origin.toGeodetic({6.0, 1.0, 0.0});
	s.gpsSigma = 2.0;
	return s;
}

std::string iniFor(const std::string& creationKeys, const std::string& likelihoodKeys = "")
{
	return "[MetricMap]\nsemanticWalls_count=1\n"
		   "[MetricMap_semanticWalls_00_creationOpts]\n" +
		   creationKeys + "\n[MetricMap_semanticWalls_00_likelihoodOpts]\n" + likelihoodKeys + "\n";
}

CSemanticWallMap::Ptr mapFromIni(const mrpt::config::CConfigFileBase& ini, mrpt::maps::CMultiMetricMap& multi)
{
	mrpt::maps::TSetOfMetricMapInitializers inits;
	inits.loadFromConfigFile(ini, "MetricMap");
	REQUIRE(inits.size() == 1);
	multi.setListOfMaps(inits);
	REQUIRE(multi.maps.size() == 1);
	auto m = multi.mapByClass<CSemanticWallMap>();
	REQUIRE(m);
	return m;
}
}  // namespace

TEST_CASE("CSemanticWallMap: geometry, index and text", "[map]")
{
	CSemanticWallMap map;
	CHECK(map.isEmpty());
	CHECK(map.index().wallCount() == 0);
	map.setGeometry(sampleGeometry());
	CHECK_FALSE(map.isEmpty());
	CHECK(map.index().wallCount() == 45);
	CHECK(map.geometry().landmarks.size() == 48);
	const std::string s = map.asString();
	CHECK_THAT(s, Catch::Contains("3 rows") && Catch::Contains("48 landmarks (36 trunks, 12 poles)") &&
					  Catch::Contains("45 walls (27 trunk, 18 pole)"));
	// The map is static.
	CObservationSemanticScan obs;
	CHECK_FALSE(map.insertObservation(obs));
	map.clear();
	CHECK(map.isEmpty());
	CHECK(map.index().wallCount() == 0);
}

TEST_CASE("CSemanticWallMap: serialization round trip", "[map]")
{
	CSemanticWallMap map(sampleGeometry());
	map.likelihoodOptions = sampleOptions();

	const auto back = std::dynamic_pointer_cast<CSemanticWallMap>(deserialize(serializedBytes(map)));
	REQUIRE(back);
	requireSameGeometry(back->geometry(), map.geometry());
	// The file holds the geometry; the likelihood options are the configuration's.
	CHECK(back->likelihoodOptions == spf::TSemanticLikelihoodOptions{});
	CHECK(back->index().wallCount() == map.index().wallCount());	 // rebuilt on load
	CHECK(back->index().entryCount() == map.index().entryCount());

	// Through a gz file, and the loaded map evaluates identically.
	const std::string path = tempPath("roundtrip.smap.gz");
	map.saveToFile(path);
	const auto loaded = CSemanticWallMap::loadFromFile(path);
	requireSameGeometry(loaded->geometry(), map.geometry());
	CHECK(loaded->likelihoodOptions == spf::TSemanticLikelihoodOptions{});
	loaded->likelihoodOptions = map.likelihoodOptions;
	const auto scan = sampleScan(map.geometry().origin);
	for (const CPose2D& p : {CPose2D(6, 1.25, 0.1), CPose2D(3, 1.0, -2.0), CPose2D(20, 7, 1)})
		CHECK(loaded->evaluate(scan, p) == map.evaluate(scan, p));
}

TEST_CASE("CSemanticWallMap: bad map files are reported by path", "[map]")
{
	using spf::test::contains;
	using spf::test::errorOf;
	std::string e = errorOf([] { CSemanticWallMap::loadFromFile(tempPath("does-not-exist.gz")); });
	CHECK(contains(e, "does-not-exist.gz"));

	const std::string garbage = tempPath("garbage.gz");
	std::ofstream(garbage) << "this is not a map";
	e = errorOf([&] { CSemanticWallMap::loadFromFile(garbage); });
	CHECK(contains(e, "garbage.gz"));
	CHECK(contains(e, "not a readable semantic wall map"));

	const std::string other = tempPath("odometry.gz");
	{
		mrpt::io::CFileGZOutputStream f(other);
		auto a = mrpt::serialization::archiveFrom(f);
		a << mrpt::obs::CObservationOdometry();
	}
	e = errorOf([&] { CSemanticWallMap::loadFromFile(other); });
	CHECK(contains(e, "not a semantic wall map"));
	CHECK(contains(e, "CObservationOdometry"));

	// Truncated file.
	const std::string good = tempPath("to-truncate.gz");
	CSemanticWallMap(sampleGeometry()).saveToFile(good);
	const std::string truncated = tempPath("truncated.smap");
	{
		mrpt::io::CMemoryStream buf;
		auto out = mrpt::serialization::archiveFrom(buf);
		out << CSemanticWallMap(sampleGeometry());
		std::ofstream t(truncated, std::ios::binary);
		t.write(static_cast<const char*>(buf.getRawBufferData()), std::streamsize(buf.getTotalBytesCount() / 2));
	}
	e = errorOf([&] { CSemanticWallMap::loadFromFile(truncated); });
	CHECK(contains(e, "truncated.smap"));

	CHECK(contains(errorOf([] { CSemanticWallMap().saveToFile("/nonexistent-dir/x.gz"); }),
				   "/nonexistent-dir/x.gz"));
}

TEST_CASE("CSemanticWallMap: unknown serialization version", "[map]")
{
	auto bytes = serializedBytes(CSemanticWallMap(sampleGeometry()));
	const std::string name = "spf::CSemanticWallMap";
	REQUIRE(bytes[0] == (name.size() | 0x80));
	REQUIRE(std::string(reinterpret_cast<const char*>(bytes.data() + 1), name.size()) == name);
	REQUIRE(bytes[kMapVersionByte] == 6);	// the current version
	bytes[kMapVersionByte] = 7;
	CHECK_THROWS_WITH(deserialize(bytes), Catch::Contains("unknown serialization version"));
}

TEST_CASE("CSemanticWallMap: streams of versions 0 to 5 still load, their stored options ignored", "[map]")
{
	// Versions 0 to 5 stored likelihood options after the geometry (each version a few more);
	// a loaded map has the defaults, whatever the file stored: the options are the config's.
	CSemanticWallMap map(sampleGeometry());
	auto stored = sampleOptions();
	stored.landmark_match_class = true;
	stored.landmark_weight = 2.5;
	stored.range_error_cap = 0.4;
	for (int version = 0; version <= 5; ++version)
	{
		INFO("version " << version);
		const auto old = spf::test::legacyMapBytes(map, stored, version);
		const auto back =
			std::dynamic_pointer_cast<CSemanticWallMap>(deserialize(std::vector<unsigned char>(old.begin(), old.end())));
		REQUIRE(back);
		requireSameGeometry(back->geometry(), map.geometry());
		CHECK(back->likelihoodOptions == spf::TSemanticLikelihoodOptions{});
		// Through a file, and the loaded map saves as the current version.
		const std::string path = tempPath("version" + std::to_string(version) + ".smap");
		std::ofstream(path, std::ios::binary) << old;
		const auto loaded = CSemanticWallMap::loadFromFile(path);
		requireSameGeometry(loaded->geometry(), map.geometry());
		CHECK(serializedBytes(*loaded) == serializedBytes(map));
	}
}

TEST_CASE("CSemanticWallMap: created from an ini [MetricMap] section with map_file", "[map]")
{
	CSemanticWallMap saved(sampleGeometry());
	saved.likelihoodOptions = sampleOptions();	// not in the file: the ini's options apply
	const std::string path = tempPath("from-ini.smap.gz");
	saved.saveToFile(path);

	const mrpt::config::CConfigFileMemory ini(
		iniFor("map_file=" + path, "sigma_obs=0.1\nlambda_m=3\nuse_gps=false\n"));
	mrpt::maps::CMultiMetricMap multi;
	const auto map = mapFromIni(ini, multi);
	requireSameGeometry(map->geometry(), saved.geometry());
	CHECK(map->likelihoodOptions.sigma_obs == 0.1);
	CHECK(map->likelihoodOptions.lambda_m == 3.0);
	CHECK_FALSE(map->likelihoodOptions.use_gps);
	CHECK(map->likelihoodOptions.lambda_h == 4.0);	// missing key: the default

	// The likelihood through CMultiMetricMap equals the direct call.
	const auto scan = sampleScan(saved.geometry().origin);
	for (const CPose2D& p : {CPose2D(6, 1.25, 0.1), CPose2D(3, 1.0, -2.0), CPose2D(8, 3.75, 3)})
	{
		const double direct = spf::semanticLogLikelihood(
			map->index(), map->likelihoodOptions, map->geometry().origin, scan, p);
		CHECK(multi.computeObservationLikelihood(scan, mrpt::poses::CPose3D(p)) == direct);
		CHECK(direct < 0);
	}
	// Other observation types: 0 (the multi-map sums every sub-map's value).
	mrpt::obs::CObservationOdometry odo;
	CHECK(multi.computeObservationLikelihood(odo, mrpt::poses::CPose3D(6, 1.25, 0, 0, 0, 0)) == 0.0);
	CHECK_FALSE(map->canComputeObservationLikelihood(odo));
	CHECK(map->canComputeObservationLikelihood(scan));
}

// MRPT's pf-localization scores the scans of the exported semantic rawlog (one per sensory
// frame) through CMultiMetricMap: the free-space beams (range +inf) must come back from the
// stream and cost there what they cost in spf localize.
TEST_CASE("CSemanticWallMap: free-space beams read back from a sensory frame score the same through CMultiMetricMap", "[map]")
{
	const CSemanticWallMap saved(sampleGeometry());
	const std::string path = tempPath("free-space.smap.gz");
	saved.saveToFile(path);
	const mrpt::config::CConfigFileMemory ini(iniFor("map_file=" + path));
	mrpt::maps::CMultiMetricMap multi;
	const auto map = mapFromIni(ini, multi);

	auto scan = sampleScan(saved.geometry().origin);
	const std::size_t returns = scan.beams.size();
	constexpr float kFree = std::numeric_limits<float>::infinity();
	scan.beams.push_back({kFree, 0.0f, LandmarkClass::Background});  // along the corridor: no wall within range
	scan.beams.push_back({kFree, float(M_PI / 2), LandmarkClass::Background});	// across: row 1 at 1.25 m
	mrpt::obs::CSensoryFrame sf;
	sf.insert(CObservationSemanticScan::Create(scan));
	const auto back = std::dynamic_pointer_cast<mrpt::obs::CSensoryFrame>(deserialize(serializedBytes(sf)));
	REQUIRE(back);
	const auto read = back->getObservationByClass<CObservationSemanticScan>();
	REQUIRE(read);
	REQUIRE(read->beams.size() == returns + 2);
	CHECK(read->beams[returns].isFreeSpace());
	CHECK(read->beams[returns + 1].isFreeSpace());

	CObservationSemanticScan returnsOnly = *read;
	returnsOnly.beams.resize(returns);
	const CPose2D p(6, 1.25, 0.1);
	spf::LikelihoodBreakdown b;
	const double withFree = map->evaluate(*read, p, &b);
	CHECK(b.freeSpaceHits == 1);
	CHECK(multi.computeObservationLikelihood(*read, mrpt::poses::CPose3D(p)) == withFree);
	CHECK(withFree < map->evaluate(returnsOnly, p));
}

TEST_CASE("CSemanticWallMap: ini paths relative to the ini file; survey_file", "[map]")
{
	const fs::path dir = fs::path(tempPath("ini-dir"));
	fs::create_directories(dir);
	CSemanticWallMap(sampleGeometry()).saveToFile((dir / "vineyard.smap.gz").string());
	const fs::path iniPath = dir / "map.ini";
	std::ofstream(iniPath) << iniFor("map_file=vineyard.smap.gz");
	const mrpt::config::CConfigFile ini(iniPath.string());
	mrpt::maps::CMultiMetricMap multi;
	CHECK(mapFromIni(ini, multi)->geometry().walls.size() == 45);

	// Built from the Riseholme survey with the default survey configuration.
	const std::string survey = std::string(SPF_SOURCE_DIR) + "/maps/riseholme/riseholme_poles_trunk.geojson";
	const mrpt::config::CConfigFileMemory fromSurvey(iniFor("survey_file=" + survey));
	mrpt::maps::CMultiMetricMap multi2;
	const auto m = mapFromIni(fromSurvey, multi2);
	CHECK(m->geometry().rowNames.size() == 10);
	CHECK(m->geometry().landmarks.size() == 160);
	CHECK(m->index().wallCount() == m->geometry().walls.size());
	CHECK(m->geometry().walls.size() == 150);

	// With an explicit survey configuration: Riseholme's adds the rows' end assemblies.
	const mrpt::config::CConfigFileMemory withConfig(iniFor(
		"survey_file=" + survey + "\nsurvey_config=" + SPF_SOURCE_DIR + "/cfg/survey/riseholme.yaml"));
	mrpt::maps::CMultiMetricMap multi3;
	CHECK(mapFromIni(withConfig, multi3)->geometry().landmarks.size() == 160 + 20);
}

TEST_CASE("CSemanticWallMap: bad ini definitions", "[map]")
{
	using spf::test::contains;
	// MRPT's map factory re-throws our spf::Error as its own exception type, with the
	// message kept: check the message.
	auto errorOf = [](const std::string& text) -> std::string {
		try
		{
			const mrpt::config::CConfigFileMemory ini(text);
			mrpt::maps::TSetOfMetricMapInitializers inits;
			inits.loadFromConfigFile(ini, "MetricMap");
			mrpt::maps::CMultiMetricMap multi;
			multi.setListOfMaps(inits);
		}
		catch (const std::exception& e)
		{
			return e.what();
		}
		return "";
	};
	CHECK(contains(errorOf(iniFor("")), "exactly one of map_file and survey_file"));
	CHECK(contains(errorOf(iniFor("map_file=a.gz\nsurvey_file=b.geojson")),
				   "exactly one of"));
	CHECK(contains(errorOf(iniFor("map_file=" + tempPath("missing.gz"))),
				   "missing.gz"));
	CHECK(contains(errorOf(iniFor("survey_file=" + tempPath("missing.geojson"))),
				   "missing.geojson"));
	CHECK(contains(errorOf(iniFor("map_file=x.gz", "sigma_obs=-1")), "sigma_obs"));
}

TEST_CASE("CSemanticWallMap: CSV representation and visualization", "[map]")
{
	const CSemanticWallMap map(sampleGeometry());
	const std::string prefix = tempPath("repr");
	map.saveMetricMapRepresentationToFile(prefix);
	auto lines = [](const std::string& path) {
		std::ifstream f(path);
		REQUIRE(f);
		std::vector<std::string> out;
		for (std::string l; std::getline(f, l);) out.push_back(l);
		return out;
	};
	const auto walls = lines(prefix + "_walls.csv");
	REQUIRE(walls.size() == 46);
	CHECK(walls[0] == "x0,y0,x1,y1,class,row");
	CHECK(walls[1].substr(walls[1].size() - 10) == "pole,row_1");
	const auto lms = lines(prefix + "_landmarks.csv");
	REQUIRE(lms.size() == 49);
	CHECK(lms[0] == "x,y,class,row,id");

	mrpt::opengl::CSetOfObjects scene;
	map.getVisualizationInto(scene);
	auto poles = std::dynamic_pointer_cast<mrpt::opengl::CSetOfLines>(scene.getByName("walls_pole"));
	auto trunks = std::dynamic_pointer_cast<mrpt::opengl::CSetOfLines>(scene.getByName("walls_trunk"));
	auto points = std::dynamic_pointer_cast<mrpt::opengl::CPointCloud>(scene.getByName("landmarks"));
	REQUIRE(poles);
	REQUIRE(trunks);
	REQUIRE(points);
	CHECK(poles->size() == 18);
	CHECK(trunks->size() == 27);
	CHECK(points->size() == 48);
}

TEST_CASE("CSemanticWallMap: a corrupt record count allocates nothing for records that are not there", "[map]")
{
	// Found by fuzz_map: a version-0 map whose row count is corrupt (within the 5e7 bound) and
	// whose third row name has a corrupt length. Sizing the rows from the count took 1.6 GB.
	const std::string path = std::string(SPF_SOURCE_DIR) + "/tests/fuzz/corpus/map/regression_row_count.spfmap";
	rusage before{}, after{};
	getrusage(RUSAGE_SELF, &before);
	CHECK_THROWS_WITH(spf::CSemanticWallMap::loadFromFile(path), Catch::Contains("row name 2 has a corrupt length"));
	getrusage(RUSAGE_SELF, &after);
	CHECK(after.ru_maxrss - before.ru_maxrss < 200 * 1024);	 // kB: the peak did not grow by the rows' 1.6 GB
}
