#include "libspf/io/RawlogWriter.h"

#include <mrpt/io/CStream.h>
#include <mrpt/serialization/CArchive.h>

#include <filesystem>

#include "libspf/core/Error.h"

namespace spf
{
namespace
{
// Append-only in-memory stream over a vector whose allocation survives between objects
// (MRPT's CMemoryStream frees it on clear(): megabytes of page faults per camera frame).
class AppendStream : public mrpt::io::CStream
{
   public:
	explicit AppendStream(std::vector<std::uint8_t>& data) : m_data(data) {}
	size_t Read(void*, size_t) override { return 0; }
	size_t Write(const void* p, size_t n) override
	{
		const auto* b = static_cast<const std::uint8_t*>(p);
		m_data.insert(m_data.end(), b, b + n);
		return n;
	}
	uint64_t Seek(int64_t, CStream::TSeekOrigin) override { return m_data.size(); }
	uint64_t getTotalBytesCount() const override { return m_data.size(); }
	uint64_t getPosition() const override { return m_data.size(); }

   private:
	std::vector<std::uint8_t>& m_data;
};
}  // namespace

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
	if (m_closed) throw Error(m_path + ": write after close");
	m_buffer.clear();
	try
	{
		AppendStream memory(m_buffer);
		auto arch = mrpt::serialization::archiveFrom(memory);
		arch << obj;
	}
	catch (const std::exception& e)
	{
		throw Error(m_path + ": cannot serialize a " + obj.GetRuntimeClass()->className + ": " + e.what());
	}
	if (m_out->Write(m_buffer.data(), m_buffer.size()) != m_buffer.size()) throw Error(m_path + ": write error");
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
