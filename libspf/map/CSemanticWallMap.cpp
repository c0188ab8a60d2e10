#include "libspf/map/CSemanticWallMap.h"

#include <mrpt/config/CConfigFile.h>
#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/opengl/CPointCloud.h>
#include <mrpt/opengl/CSetOfLines.h>
#include <mrpt/opengl/CSetOfObjects.h>
#include <mrpt/io/CMemoryStream.h>
#include <mrpt/serialization/CArchive.h>
#include <zlib.h>

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <set>
#include <tuple>
#include <cmath>
#include <algorithm>
#include <sstream>

#include "libspf/core/PathChecks.h"
#include "libspf/core/Error.h"
#include "libspf/core/ExceptionText.h"
#include "libspf/core/AtomicFile.h"
#include "libspf/core/CCheckedInputStream.h"
#include "libspf/map/SurveyMapBuilder.h"

IMPLEMENTS_SERIALIZABLE(CSemanticWallMap, mrpt::maps::CMetricMap, spf)
MAP_DEFINITION_REGISTER("spf::CSemanticWallMap,semanticWalls", spf::CSemanticWallMap)

namespace spf
{
namespace
{
// Counts beyond these in a map file mean the file is corrupt (the Riseholme map has 160
// landmarks; a 100 ha vineyard about a million).
constexpr std::uint32_t kMaxRecords = 50'000'000;

std::uint32_t readCount(mrpt::serialization::CArchive& in, const char* what)
{
	const auto n = in.ReadAs<std::uint32_t>();
	if (n > kMaxRecords)
		throw Error(std::string("semantic wall map: corrupt ") + what + " count " + std::to_string(n));
	return n;
}

// Row names and landmark ids are short: a longer length is a corrupt file, refused before
// anything is allocated for it.
constexpr std::uint32_t kMaxStringLength = 4096;

std::string readString(mrpt::serialization::CArchive& in, const char* what, std::size_t i)
{
	const auto n = in.ReadAs<std::uint32_t>();
	if (n > kMaxStringLength)
		throw Error(std::string("semantic wall map: ") + what + " " + std::to_string(i) + " has a corrupt length (" +
					std::to_string(n) + " bytes)");
	std::string str(n, '\0');
	if (n && in.ReadBuffer(str.data(), n) != n) throw Error(std::string("semantic wall map: truncated ") + what);
	return str;
}

// Plausibility of what a map holds: a vineyard's local frame spans a few kilometres.
constexpr double kMaxCoordinateM = 1e5;
constexpr double kMinHeightM = -1000, kMaxHeightM = 10000;

void checkCoordinate(double v, const char* what, std::size_t i)
{
	if (!std::isfinite(v) || std::abs(v) > kMaxCoordinateM)
		throw Error(std::string("semantic wall map: ") + what + " " + std::to_string(i) + " has coordinate " +
					std::to_string(v) + " m (not finite or beyond 100 km of the origin)");
}

// Values a well-formed map has: finite coordinates near the origin, a plausible origin
// height, and walls that join landmarks of their own row (the builder's rule).
void validateGeometry(const MapGeometry& g)
{
	if (!(g.origin.heightM() >= kMinHeightM && g.origin.heightM() <= kMaxHeightM))
		throw Error("semantic wall map: origin height " + std::to_string(g.origin.heightM()) + " m is implausible");
	for (std::size_t i = 0; i < g.landmarks.size(); ++i)
	{
		checkCoordinate(g.landmarks[i].x, "landmark", i);
		checkCoordinate(g.landmarks[i].y, "landmark", i);
	}
	for (std::size_t i = 0; i < g.walls.size(); ++i)
	{
		const Wall& w = g.walls[i];
		for (double v : {w.x0, w.y0, w.x1, w.y1}) checkCoordinate(v, "wall", i);
	}
	if (g.landmarks.empty()) return;
	// The builder copies the landmarks' coordinates into the walls: they match exactly.
	std::set<std::tuple<int, double, double>> points;
	for (const Landmark& m : g.landmarks) points.emplace(m.row, m.x, m.y);
	auto isLandmarkOfRow = [&](double x, double y, int row) { return points.count({row, x, y}) > 0; };
	for (std::size_t i = 0; i < g.walls.size(); ++i)
	{
		const Wall& w = g.walls[i];
		if (!isLandmarkOfRow(w.x0, w.y0, w.row) || !isLandmarkOfRow(w.x1, w.y1, w.row))
			throw Error(
				"semantic wall map: wall " + std::to_string(i) + " does not join two landmarks of its row '" +
				g.rowNames[std::size_t(w.row)] + "'");
	}
}

LandmarkClass readClass(mrpt::serialization::CArchive& in, const char* what, std::size_t i)
{
	const auto c = in.ReadAs<std::uint8_t>();
	if (c >= kNumClasses)
		throw Error(std::string("semantic wall map: ") + what + " " + std::to_string(i) +
					" has unknown class " + std::to_string(int(c)));
	return static_cast<LandmarkClass>(c);
}

// Versions 0 to 5 stored likelihood options after the walls; they are read past and ignored
// (the options come from the configuration). Each version appended fields: v1
// alpha_per_particle (bool) and range_error_cap (double); v2 landmark_weight, landmark_sigma,
// landmark_gate (double), landmark_match_class (bool); v3 gps_outlier_k; v4 obs_scale (double).
void skipStoredOptions(mrpt::serialization::CArchive& in, uint8_t version)
{
	double d = 0;
	bool b = false;
	for (int i = 0; i < 7; ++i) in >> d;  // sigma_obs lambda_h lambda_m max_range weight_pole/_trunk/_background
	in >> b >> b;  // use_background use_gps
	for (int i = 0; i < 4; ++i) in >> d;  // gps_sigma alpha_K alpha_min alpha_max
	in >> b >> d;  // adaptive_alpha static_alpha
	if (version >= 1) in >> b >> d;
	if (version >= 2) in >> d >> d >> d >> b;
	if (version >= 3) in >> d;
	if (version >= 4) in >> d;
}

std::string resolve(const std::string& path, const std::string& baseDir)
{
	if (path.empty() || baseDir.empty() || std::filesystem::path(path).is_absolute()) return path;
	return (std::filesystem::path(baseDir) / path).string();
}
}  // namespace

CSemanticWallMap::CSemanticWallMap(MapGeometry geometry) { setGeometry(std::move(geometry)); }

void CSemanticWallMap::setGeometry(MapGeometry geometry)
{
	WallIndex index(geometry.walls);  // may throw: leave the map unchanged then
	LandmarkIndex landmarkIndex(geometry.landmarks);
	m_geometry = std::move(geometry);
	m_index = std::move(index);
	m_landmarkIndex = std::move(landmarkIndex);
}

double CSemanticWallMap::evaluate(
	const CObservationSemanticScan& obs, const mrpt::poses::CPose2D& robotPose,
	LikelihoodBreakdown* breakdown) const
{
	return semanticLogLikelihood(
		m_index, likelihoodOptions, m_geometry.origin, obs, robotPose, breakdown, &m_landmarkIndex);
}

void CSemanticWallMap::evaluateTranslated(const CObservationSemanticScan& obs, const mrpt::poses::CPose2D& robotPose,
	const mrpt::math::TPoint2D* translations, std::size_t count, double* out) const
{
	semanticLogLikelihoodTranslated(
		m_index, likelihoodOptions, m_geometry.origin, obs, robotPose, translations, count, out, &m_landmarkIndex);
}

// ---------------------------------------------------------------- CMetricMap

void CSemanticWallMap::internal_clear() { setGeometry(MapGeometry{}); }

bool CSemanticWallMap::internal_insertObservation(
	const mrpt::obs::CObservation&, const std::optional<const mrpt::poses::CPose3D>&)
{
	return false;
}

double CSemanticWallMap::internal_computeObservationLikelihood(
	const mrpt::obs::CObservation& obs, const mrpt::poses::CPose3D& takenFrom) const
{
	const auto* scan = dynamic_cast<const CObservationSemanticScan*>(&obs);
	if (!scan) return 0.0;
	return evaluate(*scan, mrpt::poses::CPose2D(takenFrom));
}

bool CSemanticWallMap::internal_canComputeObservationLikelihood(
	const mrpt::obs::CObservation& obs) const
{
	return dynamic_cast<const CObservationSemanticScan*>(&obs) != nullptr;
}

bool CSemanticWallMap::isEmpty() const
{
	return m_geometry.walls.empty() && m_geometry.landmarks.empty();
}

void CSemanticWallMap::saveMetricMapRepresentationToFile(const std::string& prefix) const
{
	AtomicFile walls(prefix + "_walls.csv"), landmarks(prefix + "_landmarks.csv");
	std::ostream& w = walls.stream();
	std::ostream& l = landmarks.stream();
	w << std::setprecision(10) << "x0,y0,x1,y1,class,row\n";
	for (const Wall& s : m_geometry.walls)
		w << s.x0 << ',' << s.y0 << ',' << s.x1 << ',' << s.y1 << ',' << spf::className(s.cls) << ','
		  << m_geometry.rowNames.at(std::size_t(s.row)) << '\n';
	l << std::setprecision(10) << "x,y,class,row,id\n";
	for (const Landmark& m : m_geometry.landmarks)
		l << m.x << ',' << m.y << ',' << spf::className(m.cls) << ','
		  << m_geometry.rowNames.at(std::size_t(m.row)) << ',' << m.id << '\n';
	walls.commit();
	landmarks.commit();
}

void CSemanticWallMap::getVisualizationInto(mrpt::opengl::CSetOfObjects& o) const
{
	if (!genericMapParams.enableSaveAs3DObject) return;
	auto lines = [&](LandmarkClass c, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
		auto set = mrpt::opengl::CSetOfLines::Create();
		set->setName(std::string("walls_") + std::string(spf::className(c)));
		set->setColor_u8(r, g, b);
		set->setLineWidth(3.0f);
		for (const Wall& w : m_geometry.walls)
			if (w.cls == c) set->appendLine(w.x0, w.y0, 0.0, w.x1, w.y1, 0.0);
		o.insert(set);
	};
	lines(LandmarkClass::Pole, 220, 30, 30);
	lines(LandmarkClass::Trunk, 140, 90, 40);
	auto points = mrpt::opengl::CPointCloud::Create();
	points->setName("landmarks");
	points->setColor_u8(20, 20, 20);
	points->setPointSize(6.0f);
	for (const Landmark& m : m_geometry.landmarks)
		points->insertPoint(float(m.x), float(m.y), 0.0f);
	o.insert(points);
}

std::string CSemanticWallMap::asString() const
{
	std::size_t lm[kNumClasses] = {}, walls[kNumClasses] = {};
	for (const Landmark& m : m_geometry.landmarks) ++lm[classIndex(m.cls)];
	for (const Wall& w : m_geometry.walls) ++walls[classIndex(w.cls)];
	std::ostringstream s;
	s << std::setprecision(10) << "CSemanticWallMap: " << m_geometry.rowNames.size() << " rows, "
	  << m_geometry.landmarks.size() << " landmarks (" << lm[classIndex(LandmarkClass::Trunk)]
	  << " trunks, " << lm[classIndex(LandmarkClass::Pole)] << " poles), "
	  << m_geometry.walls.size() << " walls (" << walls[classIndex(LandmarkClass::Trunk)]
	  << " trunk, " << walls[classIndex(LandmarkClass::Pole)] << " pole), origin lat "
	  << m_geometry.origin.latDeg() << " lon " << m_geometry.origin.lonDeg() << " h "
	  << m_geometry.origin.heightM();
	return s.str();
}

// ---------------------------------------------------------------- serialization

uint8_t CSemanticWallMap::serializeGetVersion() const { return 6; }

namespace
{
// The geometry fields, as every version has them. Versions 0 to 4 are these fields followed by
// likelihood options; version 5 stores the version-4 fields as one block followed by its
// CRC-32; version 6 is version 5 without the options (the map file holds geometry only).
void writePayload(mrpt::serialization::CArchive& out, const mrpt::maps::TMapGenericParams& params, const MapGeometry& g)
{
	out << params;
	out << g.origin.latDeg() << g.origin.lonDeg() << g.origin.heightM();
	out.WriteAs<std::uint32_t>(g.rowNames.size());
	for (const std::string& r : g.rowNames) out << r;
	out.WriteAs<std::uint32_t>(g.landmarks.size());
	for (const Landmark& m : g.landmarks)
	{
		out << m.x << m.y;
		out.WriteAs<std::uint8_t>(classIndex(m.cls));
		out.WriteAs<std::int32_t>(m.row);
		out << m.id;
	}
	out.WriteAs<std::uint32_t>(g.walls.size());
	for (const Wall& w : g.walls)
	{
		out << w.x0 << w.y0 << w.x1 << w.y1;
		out.WriteAs<std::uint8_t>(classIndex(w.cls));
		out.WriteAs<std::int32_t>(w.row);
	}
}

void readPayload(mrpt::serialization::CArchive& in, mrpt::maps::TMapGenericParams& params, MapGeometry& g)
{
	in >> params;
	double lat = 0, lon = 0, h = 0;
	in >> lat >> lon >> h;
	g.origin = GeoOrigin(lat, lon, h);
	// The records are appended as they are read, not sized from the counts: memory grows only
	// with records that are really there (a corrupt count of 5e7 rows would otherwise allocate
	// 1.6 GB before the read fails).
	const std::size_t rows = readCount(in, "row");
	for (std::size_t i = 0; i < rows; ++i) g.rowNames.push_back(readString(in, "row name", i));
	auto checkRow = [&](int row, const char* what, std::size_t i) {
		if (row < 0 || std::size_t(row) >= g.rowNames.size())
			throw Error(std::string("semantic wall map: ") + what + " " + std::to_string(i) + " has row " +
						std::to_string(row) + " of " + std::to_string(g.rowNames.size()));
	};
	const std::size_t landmarks = readCount(in, "landmark");
	for (std::size_t i = 0; i < landmarks; ++i)
	{
		Landmark& m = g.landmarks.emplace_back();
		in >> m.x >> m.y;
		m.cls = readClass(in, "landmark", i);
		m.row = in.ReadAs<std::int32_t>();
		checkRow(m.row, "landmark", i);
		m.id = readString(in, "landmark id", i);
	}
	const std::size_t walls = readCount(in, "wall");
	for (std::size_t i = 0; i < walls; ++i)
	{
		Wall& w = g.walls.emplace_back();
		in >> w.x0 >> w.y0 >> w.x1 >> w.y1;
		w.cls = readClass(in, "wall", i);
		w.row = in.ReadAs<std::int32_t>();
		checkRow(w.row, "wall", i);
	}
}

// A payload larger than this is a corrupt length (the Riseholme map's is 13 kB).
constexpr std::uint64_t kMaxPayloadBytes = 1ull << 31;

std::uint32_t crcOf(const std::uint8_t* data, std::size_t n)
{
	uLong crc = crc32(0L, Z_NULL, 0);
	while (n > 0)
	{
		const auto chunk = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
		crc = crc32(crc, data, chunk);
		data += chunk;
		n -= chunk;
	}
	return static_cast<std::uint32_t>(crc);
}
}  // namespace

void CSemanticWallMap::serializeTo(mrpt::serialization::CArchive& out) const
{
	mrpt::io::CMemoryStream block;
	{
		auto arch = mrpt::serialization::archiveFrom(block);
		writePayload(arch, genericMapParams, m_geometry);
	}
	const auto n = block.getTotalBytesCount();
	const auto* data = static_cast<const std::uint8_t*>(block.getRawBufferData());
	out.WriteAs<std::uint64_t>(n);
	out.WriteBuffer(data, n);
	out.WriteAs<std::uint32_t>(crcOf(data, n));
}

namespace
{
/** A checksummed block (versions 5 and 6): uint64 length, the bytes, their CRC-32. */
std::vector<std::uint8_t> readChecksummedBlock(mrpt::serialization::CArchive& in)
{
	const auto n = in.ReadAs<std::uint64_t>();
	if (n > kMaxPayloadBytes) throw Error("semantic wall map: corrupt payload length " + std::to_string(n));
	// Read in chunks: memory grows only with bytes that are really there.
	std::vector<std::uint8_t> data;
	while (data.size() < n)
	{
		const std::size_t chunk = std::min<std::uint64_t>(n - data.size(), 1u << 20);
		const std::size_t at = data.size();
		data.resize(at + chunk);
		if (in.ReadBuffer(data.data() + at, chunk) != chunk) throw Error("semantic wall map: truncated payload");
	}
	const auto stored = in.ReadAs<std::uint32_t>();
	const auto actual = crcOf(data.data(), data.size());
	if (stored != actual)
		throw Error("semantic wall map: checksum mismatch (the file is corrupt): stored CRC-32 " +
					std::to_string(stored) + ", payload has " + std::to_string(actual));
	return data;
}
}  // namespace

void CSemanticWallMap::serializeFrom(mrpt::serialization::CArchive& in, uint8_t version)
{
	mrpt::maps::TMapGenericParams params;
	MapGeometry g;
	switch (version)
	{
		case 0:
		case 1:
		case 2:
		case 3:
		case 4:
			readPayload(in, params, g);
			skipStoredOptions(in, version);
			break;
		case 5:
		case 6:
		{
			auto data = readChecksummedBlock(in);
			mrpt::io::CMemoryStream block;
			block.assignMemoryNotOwn(data.data(), data.size());
			auto arch = mrpt::serialization::archiveFrom(block);
			readPayload(arch, params, g);
			if (version == 5) skipStoredOptions(arch, 4);
			if (block.getPosition() != data.size())
				throw Error("semantic wall map: " + std::to_string(data.size() - block.getPosition()) +
							" unexpected bytes after the payload");
			break;
		}
		default: MRPT_THROW_UNKNOWN_SERIALIZATION_VERSION(version);
	}
	validateGeometry(g);
	setGeometry(std::move(g));
	genericMapParams = params;
}

void CSemanticWallMap::saveToFile(const std::string& path) const
{
	mrpt::io::CMemoryStream buf;
	try
	{
		auto arch = mrpt::serialization::archiveFrom(buf);
		arch << *this;
	}
	catch (const std::exception& e)
	{
		throw Error(path + ": writing the map failed: " + exceptionText(e));
	}
	// Written whole or not at all (temporary name, then renamed), every write checked.
	writeGzipFileAtomically(path, buf.getRawBufferData(), buf.getTotalBytesCount());
}

CSemanticWallMap::Ptr CSemanticWallMap::loadFromFile(const std::string& path)
{
	if (!isRegularFile(path)) throw Error(path + ": cannot open the map file");
	// The checked stream verifies the gzip trailer and never reads past the data. The object
	// header is read here (MRPT's layout: 0x80 | name length, class name, version; the data;
	// end flag 0x88) and the data read by serializeFrom directly, so that its errors reach the
	// user as they are, not wrapped by MRPT's ReadObject.
	try
	{
		CCheckedInputStream f(path);
		auto arch = mrpt::serialization::archiveFrom(f);
		const auto nameLength = arch.ReadAs<std::uint8_t>();
		if (!(nameLength & 0x80)) throw Error("not a readable semantic wall map (no MRPT object header)");
		std::string name(nameLength & 0x7F, '\0');
		if (arch.ReadBuffer(name.data(), name.size()) != name.size()) throw Error("not a readable semantic wall map (truncated)");
		if (name != "spf::CSemanticWallMap")
			throw Error("not a semantic wall map (the file holds a " + name + ")");
		const auto version = arch.ReadAs<std::uint8_t>();
		auto map = std::make_shared<CSemanticWallMap>();
		map->serializeFrom(arch, version);
		if (arch.ReadAs<std::uint8_t>() != 0x88)
			throw Error("semantic wall map: corrupt file (no end-of-object flag after the data)");
		if (f.getPosition() != f.getTotalBytesCount())
			throw Error(std::to_string(f.getTotalBytesCount() - f.getPosition()) + " unexpected bytes after the map");
		return map;
	}
	catch (const mrpt::serialization::CExceptionEOF&)
	{
		throw Error(path + ": truncated map file");
	}
	catch (const std::exception& e)
	{
		const std::string what = exceptionText(e);
		if (what.rfind(path, 0) == 0) throw Error(what);  // from the checked stream
		if (what.rfind("semantic wall map", 0) == 0 || what.rfind("not a", 0) == 0 ||
			dynamic_cast<const Error*>(&e))
			throw Error(path + ": " + what);
		throw Error(path + ": not a readable semantic wall map: " + what);
	}
}

// ---------------------------------------------------------------- ini map definition

CSemanticWallMap::TMapDefinition::TMapDefinition() = default;

void CSemanticWallMap::TMapDefinition::loadFromConfigFile_map_specific(
	const mrpt::config::CConfigFileBase& source, const std::string& sectionNamePrefix)
{
	const std::string creation = sectionNamePrefix + "_creationOpts";
	MRPT_LOAD_CONFIG_VAR(map_file, string, source, creation);
	MRPT_LOAD_CONFIG_VAR(survey_file, string, source, creation);
	MRPT_LOAD_CONFIG_VAR(survey_config, string, source, creation);
	if (const auto* file = dynamic_cast<const mrpt::config::CConfigFile*>(&source))
		baseDirectory = std::filesystem::path(file->getAssociatedFile()).parent_path().string();
	likelihoodOpts.loadFromConfigFile(source, sectionNamePrefix + "_likelihoodOpts");
}

void CSemanticWallMap::TMapDefinition::dumpToTextStream_map_specific(std::ostream& out) const
{
	out << "map_file      = " << map_file << "\n"
		<< "survey_file   = " << survey_file << "\n"
		<< "survey_config = " << survey_config << "\n";
	likelihoodOpts.dumpToTextStream(out);
}

mrpt::maps::CMetricMap* CSemanticWallMap::internal_CreateFromMapDefinition(
	const mrpt::maps::TMetricMapInitializer& initializer)
{
	const auto& def = dynamic_cast<const CSemanticWallMap::TMapDefinition&>(initializer);
	const std::string mapFile = resolve(def.map_file, def.baseDirectory);
	const std::string surveyFile = resolve(def.survey_file, def.baseDirectory);
	if (mapFile.empty() == surveyFile.empty())
		throw Error(
			"semanticWalls map definition: give exactly one of map_file and survey_file in "
			"its _creationOpts section");
	auto map = std::make_unique<CSemanticWallMap>();
	if (!mapFile.empty())
		map->setGeometry(loadFromFile(mapFile)->geometry());
	else
	{
		const std::string configFile = resolve(def.survey_config, def.baseDirectory);
		const SurveyConfig config = configFile.empty() ? SurveyConfig{} : loadSurveyConfig(configFile);
		map->setGeometry(buildMapFromSurvey(surveyFile, config));
	}
	map->likelihoodOptions = def.likelihoodOpts;
	map->genericMapParams = def.genericMapParams;
	return map.release();  // MRPT's factory takes ownership of a raw pointer
}
}  // namespace spf
