#include "libspf/core/CCheckedInputStream.h"

#include <zlib.h>

#include <algorithm>
#include <limits>
#include <cstring>
#include <string_view>
#include <vector>

#include "libspf/core/Error.h"

namespace spf
{
namespace
{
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

constexpr std::size_t kChunk = 1 << 20;

// Sizes are summed saturating: the top value stands for "more than any file holds".
std::string byteCount(std::uint64_t bytes)
{
	return bytes == std::numeric_limits<std::uint64_t>::max() ? std::string("more than 2^64 bytes")
															  : std::to_string(bytes) + " bytes";
}
}  // namespace

bool CCheckCursor::fill(std::size_t n)
{
	while (m_buf.size() - m_head < n && !m_end)
	{
		if (m_head > 0)
		{
			m_buf.erase(0, m_head);
			m_head = 0;
		}
		const auto have = m_buf.size();
		m_buf.resize(have + kChunk);
		auto* gz = static_cast<gzFile>(m_gz);
		const int got = gzread(gz, m_buf.data() + have, static_cast<unsigned>(kChunk));
		if (got < 0 || !gzErrorText(gz).empty())
			throw Error(
				m_path + ": corrupt or truncated gzip data after " + std::to_string(m_pos + have) +
				" decompressed bytes (" + gzErrorText(gz) + ")");
		m_buf.resize(have + static_cast<std::size_t>(got));
		if (got == 0) m_end = true;
	}
	return m_buf.size() - m_head >= n;
}

bool CCheckCursor::read(void* out, std::size_t n)
{
	if (!fill(n))
	{
		skip(std::numeric_limits<std::uint64_t>::max());
		return false;
	}
	if (out) std::memcpy(out, m_buf.data() + m_head, n);
	m_head += n;
	m_pos += n;
	return true;
}

bool CCheckCursor::skip(std::uint64_t n)
{
	for (;;)
	{
		const std::uint64_t avail = m_buf.size() - m_head;
		if (n <= avail)
		{
			m_head += static_cast<std::size_t>(n);
			m_pos += n;
			return true;
		}
		m_pos += avail;
		n -= avail;
		m_buf.clear();
		m_head = 0;
		if (!fill(1)) return false;
	}
}

int CCheckCursor::find(const std::vector<std::string_view>& needles)
{
	std::size_t longest = 1;
	for (const auto& s : needles) longest = std::max(longest, s.size());
	for (;;)
	{
		std::size_t best = std::string::npos;
		int which = -1;
		const std::string_view hay(m_buf.data() + m_head, m_buf.size() - m_head);
		for (std::size_t i = 0; i < needles.size(); ++i)
			if (const auto at = hay.find(needles[i]); at != std::string_view::npos && at < best)
			{
				best = at;
				which = static_cast<int>(i);
			}
		if (which >= 0)
		{
			m_head += best;
			m_pos += best;
			return which;
		}
		// Keep what could be the start of a needle, read more.
		const std::size_t keep = std::min(hay.size(), longest - 1);
		skip(hay.size() - keep);
		if (m_end) return skip(keep), -1;
		fill(m_buf.size() - m_head + 1);
	}
}

void CCheckCursor::claim(
	std::uint64_t offset, std::uint64_t need, std::uint64_t value, std::uint64_t plausible, std::string what)
{
	m_claims.push_back({offset, need, value, plausible, std::move(what)});
}

void CCheckCursor::refuse(std::uint64_t offset, std::string what)
{
	if (!m_refusal || offset < m_refusal->first) m_refusal = {offset, std::move(what)};
}

CCheckedInputStream::CCheckedInputStream(const std::string& path, const LayoutCheck& layoutCheck)
{
	scan(path, layoutCheck);
	m_gz = openGz(path);
}

CCheckedInputStream::~CCheckedInputStream()
{
	if (m_gz) gzclose(static_cast<gzFile>(m_gz));
}

void CCheckedInputStream::scan(const std::string& path, const LayoutCheck& layoutCheck)
{
	gzFile f = openGz(path);
	CCheckCursor cursor(f, path);
	try
	{
		if (layoutCheck) layoutCheck(cursor);
		// The rest of the data: its size, and the gzip trailer.
		cursor.skip(std::numeric_limits<std::uint64_t>::max());
	}
	catch (...)
	{
		gzclose(f);
		throw;
	}
	m_compressed = gzdirect(f) == 0;
	gzclose(f);
	m_size = cursor.position();
	// A plausible count that runs past the end is a file cut inside the object: MRPT's bounded
	// allocation for it is harmless and the read ends at the end of the data, which the reader
	// reports as a truncation. An implausible one is refused here.
	for (const auto& c : cursor.m_claims)
		// Compared with what follows the field, not summed with its offset: a need near 2^64 would wrap.
		if (const std::uint64_t remain = m_size - std::min(m_size, c.offset + 4);
			c.need > remain && c.value > c.plausible && (!m_defect || c.offset < m_defect->offset))
		{
			m_defect = Defect{
				c.offset, c.what + " (at byte " + std::to_string(c.offset) + ") needs " + byteCount(c.need) +
							  ", only " + std::to_string(remain) +
							  " follow: the file is truncated or corrupt"};
		}
	if (const auto& r = cursor.m_refusal; r && (!m_defect || r->first < m_defect->offset))
		m_defect = Defect{r->first, r->second + " (at byte " + std::to_string(r->first) + ")"};
}

size_t CCheckedInputStream::Read(void* buf, size_t count)
{
	if (m_defect && m_pos + count > m_defect->offset)
	{
		m_defectReached = true;
		throw Error(m_defect->what);
	}
	const std::uint64_t left = m_size - m_pos;
	if (left == 0) return 0;  // the end, e.g. between two objects: the caller decides
	// A read that the data ends inside is a cut object. MRPT's archive accepts a short read
	// as long as it got a byte, and would use a length field of which only some bytes exist:
	// the rest of the data is consumed (so the caller sees the end) and the read refused.
	const bool cut = count > left;
	const auto n = gzread(static_cast<gzFile>(m_gz), buf, static_cast<unsigned>(std::min<std::uint64_t>(count, left)));
	if (n < 0) throw Error("read error: " + gzErrorText(static_cast<gzFile>(m_gz)));
	m_pos += static_cast<std::uint64_t>(n);
	if (cut)
		throw Error("the data ends inside a field of " + std::to_string(count) + " bytes (at byte " +
					std::to_string(m_pos - static_cast<std::uint64_t>(n)) + ", " + std::to_string(left) + " left)");
	return static_cast<size_t>(n);
}

size_t CCheckedInputStream::Write(const void*, size_t) { throw Error("CCheckedInputStream is read-only"); }

uint64_t CCheckedInputStream::Seek(int64_t, TSeekOrigin) { throw Error("CCheckedInputStream cannot seek"); }
}  // namespace spf
