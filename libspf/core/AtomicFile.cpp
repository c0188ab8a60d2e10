#include "libspf/core/AtomicFile.h"

#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "libspf/core/Error.h"

namespace spf
{
namespace fs = std::filesystem;

namespace
{
bool isSpecialTarget(const std::string& path)
{
	std::error_code ec;
	const auto st = fs::status(path, ec);
	return !ec && fs::exists(st) && !fs::is_regular_file(st);
}
}  // namespace

AtomicFile::AtomicFile(std::string path) : m_path(std::move(path))
{
	m_tmp = isSpecialTarget(m_path) ? std::string() : m_path + ".partial";
	m_out.open(m_tmp.empty() ? m_path : m_tmp, std::ios::binary | std::ios::trunc);
	if (!m_out) throw Error(m_path + ": cannot write (" + std::strerror(errno) + ")");
}

AtomicFile::~AtomicFile()
{
	if (m_committed || m_tmp.empty()) return;
	m_out.close();
	std::error_code ec;
	fs::remove(m_tmp, ec);
}

void AtomicFile::commit()
{
	m_out.flush();
	const bool ok = static_cast<bool>(m_out);
	m_out.close();
	if (!ok || m_out.fail())
	{
		if (!m_tmp.empty())
		{
			std::error_code ec;
			fs::remove(m_tmp, ec);
		}
		throw Error(m_path + ": write error (disk full?): the file was not written");
	}
	if (!m_tmp.empty())
	{
		std::error_code ec, removed;
		fs::rename(m_tmp, m_path, ec);
		if (ec)
		{
			fs::remove(m_tmp, removed);	 // its own error code: the message is the rename's
			throw Error(m_path + ": cannot rename the written file into place (" + ec.message() + ")");
		}
	}
	m_committed = true;
}

void writeFileAtomically(const std::string& path, const std::string& content)
{
	AtomicFile f(path);
	f.stream() << content;
	f.commit();
}

void writeGzipFileAtomically(const std::string& path, const void* data, std::size_t n, int level)
{
	const std::string tmp = isSpecialTarget(path) ? std::string() : path + ".partial";
	const std::string target = tmp.empty() ? path : tmp;
	const std::string mode = "wb" + std::to_string(level);
	gzFile f = gzopen(target.c_str(), mode.c_str());
	if (!f) throw Error(path + ": cannot write (" + std::strerror(errno) + ")");
	bool ok = true;
	const auto* p = static_cast<const char*>(data);
	while (ok && n > 0)
	{
		const auto chunk = static_cast<unsigned>(std::min<std::size_t>(n, 1u << 30));
		ok = gzwrite(f, p, chunk) == static_cast<int>(chunk);
		p += chunk;
		n -= chunk;
	}
	ok = (gzclose(f) == Z_OK) && ok;
	std::error_code ec;
	if (!ok)
	{
		if (!tmp.empty()) fs::remove(tmp, ec);
		throw Error(path + ": write error (disk full?): the file was not written");
	}
	if (!tmp.empty())
	{
		fs::rename(tmp, path, ec);
		if (ec)
		{
			std::error_code removed;
			fs::remove(tmp, removed);  // its own error code: the message is the rename's
			throw Error(path + ": cannot rename the written file into place (" + ec.message() + ")");
		}
	}
}

void requireWritableDirectory(const std::string& dir)
{
	std::error_code ec;
	fs::create_directories(dir, ec);
	if (ec) throw Error(dir + ": cannot create the output directory (" + ec.message() + ")");
	const auto probe = (fs::path(dir) / ".spf-write-test").string();
	{
		std::ofstream f(probe);
		if (!f) throw Error(dir + ": output directory is not writable (" + std::strerror(errno) + ")");
	}
	fs::remove(probe, ec);
}
}  // namespace spf
