#include "libspf/io/RawlogWriter.h"

#include <mrpt/serialization/CArchive.h>

#include <cstdio>
#include <filesystem>

#include "libspf/core/Error.h"

namespace spf
{
RawlogWriter::RawlogWriter(const std::string& path, int compressionLevel)
	: m_path(path), m_partial(path + ".partial"), m_out(std::make_unique<mrpt::io::CFileGZOutputStream>())
{
	std::string err;
	if (!m_out->open(m_partial, compressionLevel, err))
		throw Error(path + ": cannot write rawlog" + (err.empty() ? "" : " (" + err + ")"));
}

RawlogWriter::~RawlogWriter()
{
	if (m_closed) return;
	m_out.reset();
	std::error_code ec;
	std::filesystem::remove(m_partial, ec);
}

void RawlogWriter::write(const mrpt::serialization::CSerializable& obj)
{
	try
	{
		auto arch = mrpt::serialization::archiveFrom(*m_out);
		arch << obj;
	}
	catch (const std::exception& e)
	{
		throw Error(m_path + ": write error: " + e.what());
	}
	++m_count;
}

void RawlogWriter::close()
{
	if (m_closed) return;
	m_out->close();
	m_out.reset();
	std::error_code ec;
	std::filesystem::rename(m_partial, m_path, ec);
	if (ec) throw Error(m_path + ": cannot move the finished rawlog into place: " + ec.message());
	m_closed = true;
}
}  // namespace spf
