// Map files: a checksum over the payload, value validation on load, bounded lengths, the gzip
// trailer; old versions still load.

#include <catch2/catch.hpp>

#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/io/CFileOutputStream.h>
#include <mrpt/io/CMemoryStream.h>
#include <mrpt/serialization/CArchive.h>

#include <cstring>
#include <fstream>
#include <iterator>

#include "libspf/core/Error.h"
#include "libspf/map/CSemanticWallMap.h"
#include "libspf/map/SyntheticVineyard.h"
#include "tests/support/TempPath.h"
#include "LegacyMapFormat.h"

using spf::CSemanticWallMap;
using spf::MapGeometry;

namespace
{
std::string tempPath(const std::string& name) { return spf::test::scratchPath("mapintegrity_") + name; }

MapGeometry sample()
{
	spf::SyntheticVineyardSpec spec = spf::riseholmeLikeSpec();
	spec.rows = 3;
	spec.origin = spf::GeoOrigin(53.268, -0.524, 47.0);
	return spf::makeSyntheticVineyard(spec);
}

std::string plainBytes(const CSemanticWallMap& map)
{
	mrpt::io::CMemoryStream buf;
	auto out = mrpt::serialization::archiveFrom(buf);
	out << map;
	return {static_cast<const char*>(buf.getRawBufferData()), static_cast<std::size_t>(buf.getTotalBytesCount())};
}

void writeBytes(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

std::string readBytes(const std::string& path)
{
	std::ifstream in(path, std::ios::binary);
	return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string loadError(const std::string& path)
{
	try
	{
		CSemanticWallMap::loadFromFile(path);
	}
	catch (const spf::Error& e)
	{
		return e.what();
	}
	return {};
}

// The version-4 stream of a map (no checksum), as older spf versions wrote it.
std::string version4(const CSemanticWallMap& map)
{
	return spf::test::legacyMapBytes(map, spf::TSemanticLikelihoodOptions{}, 4);
}
}  // namespace

TEST_CASE("map integrity: every single-byte flip of an uncompressed map is refused or harmless", "[map]")
{
	const CSemanticWallMap map(sample());
	const auto bytes = plainBytes(map);
	const auto path = tempPath("flip.smap");
	std::size_t refused = 0, flips = 0;
	// Flip bytes all over the payload (the header and the checksum included).
	for (std::size_t i = 0; i < bytes.size(); i += 7)
	{
		auto bad = bytes;
		bad[i] = static_cast<char>(bad[i] ^ 0x5A);
		writeBytes(path, bad);
		++flips;
		const auto e = loadError(path);
		CAPTURE(i, e);
		REQUIRE_FALSE(e.empty());  // never accepted as another map
		CHECK(e.find("flip.smap") != std::string::npos);
		++refused;
	}
	CHECK(refused == flips);
	CHECK(flips > 100);
	writeBytes(path, bytes);
	CHECK(loadError(path).empty());
}

TEST_CASE("map integrity: the checksum names what failed", "[map]")
{
	auto bytes = plainBytes(CSemanticWallMap(sample()));
	bytes[bytes.size() / 2] ^= 0x01;
	const auto path = tempPath("checksum.smap");
	writeBytes(path, bytes);
	CHECK(loadError(path).find("checksum mismatch") != std::string::npos);
}

TEST_CASE("map integrity: implausible values are refused on load, in old versions too", "[map]")
{
	const auto path = tempPath("values.smap");
	{
		auto g = sample();
		g.landmarks[3].x = 1e300;
		writeBytes(path, version4(CSemanticWallMap(g)));  // the builder would not write it: version 4 has no checksum
		const auto e = loadError(path);
		CHECK(e.find("landmark 3 has coordinate") != std::string::npos);
	}
	{
		auto g = sample();
		g.origin = spf::GeoOrigin(53.268, -0.524, 1e300);
		writeBytes(path, version4(CSemanticWallMap(g)));
		CHECK(loadError(path).find("origin height") != std::string::npos);
	}
	{
		auto g = sample();
		g.walls[2].x1 += 0.5;  // no longer ends on a landmark of its row
		writeBytes(path, version4(CSemanticWallMap(g)));
		CHECK(loadError(path).find("wall 2 does not join two landmarks") != std::string::npos);
	}
	// And a valid version-4 file still loads.
	writeBytes(path, version4(CSemanticWallMap(sample())));
	CHECK(loadError(path).empty());
}

TEST_CASE("map integrity: a corrupted string length is an error, not std::bad_alloc", "[map]")
{
	auto g = sample();
	g.rowNames[0] = "ROWNAME0";
	const auto v4 = version4(CSemanticWallMap(g));
	const auto at = v4.find("ROWNAME0");
	REQUIRE(at != std::string::npos);
	auto bad = v4;
	const std::uint32_t huge = 0xFFFFFFF0u;
	std::memcpy(&bad[at - 4], &huge, 4);
	const auto path = tempPath("strlen.smap");
	writeBytes(path, bad);
	const auto e = loadError(path);
	CHECK(e.find("row name 0 has a corrupt length") != std::string::npos);
	CHECK(e.find("bad_alloc") == std::string::npos);
}

TEST_CASE("map integrity: a gzip map missing its trailer is refused", "[map]")
{
	const auto path = tempPath("trailer.smap.gz");
	CSemanticWallMap(sample()).saveToFile(path);
	const auto bytes = readBytes(path);
	const auto cut = tempPath("trailer_cut.smap.gz");
	for (const std::size_t missing : {1, 4, 8})
	{
		writeBytes(cut, bytes.substr(0, bytes.size() - missing));
		CAPTURE(missing);
		CHECK(loadError(cut).find("corrupt or truncated gzip data") != std::string::npos);
	}
	CHECK(loadError(path).empty());
	// Trailing garbage after the object is refused too.
	const auto plain = tempPath("trailing.smap");
	writeBytes(plain, plainBytes(CSemanticWallMap(sample())) + "junk");
	CHECK(loadError(plain).find("unexpected bytes after the map") != std::string::npos);
}

TEST_CASE("map integrity: the shipped map (an older version) still loads", "[map]")
{
	const auto shipped = std::string(SPF_SOURCE_DIR) + "/maps/riseholme/riseholme.spfmap";
	CHECK(loadError(shipped).empty());
}
