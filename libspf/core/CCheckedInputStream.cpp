#include "libspf/core/CCheckedInputStream.h"

#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <string_view>
#include <vector>

#include "libspf/core/Error.h"

namespace spf
{
namespace
{
// MRPT 2.5's layouts (CArchive::WriteObject: 0x80 | name length, class name, version byte,
// the object's fields, end flag 0x88). Offsets are from the first byte of the object.
// Each entry names a length field that MRPT allocates from before reading what it counts.
enum class Field
{
	ScanBeams,	//!< uint32 N, then N float ranges and N validity bytes
	Label,	//!< uint32 length of a std::string
	FrameCount	//!< uint32 number of observations in a sensory frame
};

struct Layout
{
	std::string_view header;  //!< length byte, class name, version byte
	std::string_view nested;  //!< a fixed-size member object expected at nestedAt (consistency check)
	std::size_t nestedAt;
	Field field;
	std::size_t fieldAt;
};

using namespace std::string_view_literals;
// The 2D scan: aperture f32, rightToLeft u8, maxRange f32, sensorPose (a CPose3D object of 119
// bytes), then the beam count. Odometry: a CPose2D object (47 bytes), then the label. GPS:
// two timestamps (16 bytes), then the label. Sensory frame: the count right after the version.
const Layout kLayouts[] = {
	{"\xA2mrpt::obs::CObservation2DRangeScan\x07"sv, "\x94mrpt::poses::CPose3D\x03"sv, 45, Field::ScanBeams, 164},
	{"\x9Fmrpt::obs::CObservationOdometry\x02"sv, "\x94mrpt::poses::CPose2D\x01"sv, 33, Field::Label, 80},
	{"\x9Amrpt::obs::CObservationGPS\x0B"sv, ""sv, 0, Field::Label, 44},
	{"\x98mrpt::obs::CSensoryFrame\x02"sv, ""sv, 0, Field::FrameCount, 26},
};
constexpr std::size_t kMaxReach = 168;	// the farthest byte any layout above looks at
// After the scan's ranges and validity flags: stdError f32, timestamp u64, beamAperture f32,
// then the label length.
constexpr std::size_t kScanLabelAfterData = 16;

std::uint32_t u32At(const std::string& buf, std::size_t i)
{
	std::uint32_t v;
	std::memcpy(&v, buf.data() + i, 4);	 // MRPT streams are little endian, as is every target here
	return v;
}

// A claim that the bytes [fieldEnd, fieldEnd + need) exist.
struct Claim
{
	std::uint64_t fieldOffset, need;
	Field field;
	std::uint32_t value;
};

std::string describe(const Claim& c, std::uint64_t size)
{
	const std::uint64_t remain = size - std::min(size, c.fieldOffset + 4);
	std::string what;
	switch (c.field)
	{
		case Field::ScanBeams: what = "2D range scan beam count " + std::to_string(c.value); break;
		case Field::Label: what = "sensor label length " + std::to_string(c.value); break;
		case Field::FrameCount: what = "sensory frame observation count " + std::to_string(c.value); break;
	}
	return what + " (at byte " + std::to_string(c.fieldOffset) + ") needs " + std::to_string(c.need) +
		   " bytes, only " + std::to_string(remain) + " follow: the file is truncated or corrupt";
}

// Counts no real recording exceeds (a 2D LiDAR has at most a few thousand beams).
std::uint32_t plausibleMax(Field f)
{
	switch (f)
	{
		case Field::ScanBeams: return 1u << 20;
		case Field::Label: return 1u << 12;
		case Field::FrameCount: return 1u << 12;
	}
	return 0;
}

gzFile openGz(const std::string& path)
{
	gzFile f = gzopen(path.c_str(), "rb");
	if (!f) throw Error(path + ": cannot open");
	gzbuffer(f, 1 << 17);
	return f;
}

std::string gzErrorText(gzFile f)
{
	int code = Z_OK;
	const char* msg = gzerror(f, &code);
	return code == Z_OK ? std::string() : std::string(msg ? msg : "zlib error");
}
}  // namespace

CCheckedInputStream::CCheckedInputStream(const std::string& path)
{
	scan(path);
	m_gz = openGz(path);
}

CCheckedInputStream::~CCheckedInputStream()
{
	if (m_gz) gzclose(static_cast<gzFile>(m_gz));
}

void CCheckedInputStream::scan(const std::string& path)
{
	gzFile f = openGz(path);
	std::vector<Claim> claims;
	std::vector<Claim> pendingLabels;  // scan labels, whose position depends on the beam count
	std::string win;  // bytes [winStart, winStart + win.size())
	std::uint64_t winStart = 0;
	std::size_t searched = 0;  // offset in win up to which object starts have been looked for
	std::vector<char> chunk(1 << 20);
	bool end = false;
	while (!end)
	{
		const int n = gzread(f, chunk.data(), static_cast<unsigned>(chunk.size()));
		if (n < 0 || !gzErrorText(f).empty())
		{
			const auto msg = gzErrorText(f);
			const auto at = winStart + win.size();
			gzclose(f);
			throw Error(
				path + ": corrupt or truncated gzip data after " + std::to_string(at) + " decompressed bytes (" +
				msg + ")");
		}
		if (n == 0) end = true;
		win.append(chunk.data(), static_cast<std::size_t>(n));
		const std::size_t limit = end ? win.size() : (win.size() > kMaxReach ? win.size() - kMaxReach : 0);
		for (const auto& L : kLayouts)
			for (std::size_t p = win.find(L.header, searched); p != std::string::npos && p < limit;
				 p = win.find(L.header, p + 1))
			{
				if (p + L.fieldAt + 4 > win.size()) continue;  // cut inside: the reader reports it
				if (!L.nested.empty() && win.compare(p + L.nestedAt, L.nested.size(), L.nested) != 0) continue;
				const std::uint32_t v = u32At(win, p + L.fieldAt);
				const std::uint64_t at = winStart + p + L.fieldAt;
				switch (L.field)
				{
					case Field::ScanBeams:
						claims.push_back({at, 5ull * v + kScanLabelAfterData + 4, L.field, v});
						pendingLabels.push_back({at + 4 + 5ull * v + kScanLabelAfterData, 0, Field::Label, 0});
						break;
					case Field::Label: claims.push_back({at, v, L.field, v}); break;
					case Field::FrameCount: claims.push_back({at, 2ull * v, L.field, v}); break;
				}
			}
		searched = limit;
		// Scan labels that are now inside the window.
		const std::uint64_t winEnd = winStart + win.size();
		for (auto it = pendingLabels.begin(); it != pendingLabels.end();)
			if (it->fieldOffset >= winStart && it->fieldOffset + 4 <= winEnd)
			{
				const std::uint32_t v = u32At(win, static_cast<std::size_t>(it->fieldOffset - winStart));
				claims.push_back({it->fieldOffset, v, Field::Label, v});
				it = pendingLabels.erase(it);
			}
			else
				++it;
		// Keep the unsearched tail.
		if (!end && searched > 0)
		{
			win.erase(0, searched);
			winStart += searched;
			searched = 0;
		}
	}
	m_compressed = gzdirect(f) == 0;
	gzclose(f);
	m_size = winStart + win.size();
	// A plausible count that runs past the end is a file cut inside the object: MRPT's bounded
	// allocation for it is harmless and the read ends at the end of the data, which the reader
	// reports as a truncation. An implausible one is refused here.
	for (const auto& c : claims)
		if (c.fieldOffset + 4 + c.need > m_size && c.value > plausibleMax(c.field) &&
			(!m_defect || c.fieldOffset < m_defect->offset))
			m_defect = Defect{c.fieldOffset, describe(c, m_size)};
}

size_t CCheckedInputStream::Read(void* buf, size_t count)
{
	if (m_defect && m_pos + count > m_defect->offset)
	{
		m_defectReached = true;
		throw Error(m_defect->what);
	}
	count = static_cast<size_t>(std::min<std::uint64_t>(count, m_size - m_pos));
	if (count == 0) return 0;
	const int n = gzread(static_cast<gzFile>(m_gz), buf, static_cast<unsigned>(count));
	if (n < 0) throw Error("read error: " + gzErrorText(static_cast<gzFile>(m_gz)));
	m_pos += static_cast<std::uint64_t>(n);
	return static_cast<size_t>(n);
}

size_t CCheckedInputStream::Write(const void*, size_t) { throw Error("CCheckedInputStream is read-only"); }

uint64_t CCheckedInputStream::Seek(int64_t, TSeekOrigin) { throw Error("CCheckedInputStream cannot seek"); }
}  // namespace spf
