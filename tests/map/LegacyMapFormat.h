#pragma once
// Map files as versions 0 to 5 wrote them (docs/map-format.md): the geometry followed by the
// likelihood options of that version, version 5 as one checksummed block. Made from a current
// (version-6, geometry-only) stream, so that the tests can check that old files still load and
// that the options they stored are ignored.

#include <catch2/catch.hpp>
#include <mrpt/io/CMemoryStream.h>
#include <mrpt/serialization/CArchive.h>
#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <string>

#include "libspf/map/CSemanticWallMap.h"

namespace spf::test
{
/** Where the version byte sits: after the length byte and the class name. */
constexpr std::size_t kMapVersionByte = 1 + sizeof("spf::CSemanticWallMap") - 1;

inline std::string serializedMap(const CSemanticWallMap& map)
{
	mrpt::io::CMemoryStream buf;
	auto out = mrpt::serialization::archiveFrom(buf);
	out << map;
	return {static_cast<const char*>(buf.getRawBufferData()), static_cast<std::size_t>(buf.getTotalBytesCount())};
}

/** `map` in format `version` (0 to 5), storing `o` as that version did. */
inline std::string legacyMapBytes(const CSemanticWallMap& map, const TSemanticLikelihoodOptions& o, int version)
{
	const std::string v6 = serializedMap(map);
	REQUIRE(static_cast<unsigned char>(v6[kMapVersionByte]) == 6);
	// Version 6 after its version byte: uint64 length, the payload, uint32 CRC-32, end flag.
	std::uint64_t n = 0;
	std::memcpy(&n, &v6[kMapVersionByte + 1], sizeof(n));
	std::string payload = v6.substr(kMapVersionByte + 1 + sizeof(n), n);
	{
		mrpt::io::CMemoryStream buf;
		auto a = mrpt::serialization::archiveFrom(buf);
		a << o.sigma_obs << o.lambda_h << o.lambda_m << o.max_range << o.weight_pole << o.weight_trunk
		  << o.weight_background << o.use_background << o.use_gps << o.gps_sigma << o.alpha_K << o.alpha_min
		  << o.alpha_max << o.adaptive_alpha << o.static_alpha;
		if (version >= 1) a << o.alpha_per_particle << o.range_error_cap;
		if (version >= 2) a << o.landmark_weight << o.landmark_sigma << o.landmark_gate << o.landmark_match_class;
		if (version >= 3) a << o.gps_outlier_k;
		if (version >= 4) a << o.obs_scale;
		payload.append(static_cast<const char*>(buf.getRawBufferData()), buf.getTotalBytesCount());
	}
	std::string out = v6.substr(0, kMapVersionByte);
	out += static_cast<char>(version);
	if (version == 5)
	{
		const std::uint64_t length = payload.size();
		const auto crc = static_cast<std::uint32_t>(
			crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(payload.data()), static_cast<uInt>(payload.size())));
		out.append(reinterpret_cast<const char*>(&length), sizeof(length));
		out += payload;
		out.append(reinterpret_cast<const char*>(&crc), sizeof(crc));
	}
	else
		out += payload;
	out += v6.back();  // MRPT's end-of-object flag
	return out;
}
}  // namespace spf::test
