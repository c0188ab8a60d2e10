#pragma once
// The one writer of MRPT rawlogs (gzip): a sequence of serialized objects — observations (the
// observation-only layout of `spf import` / `spf simulate`) or CActionCollection +
// CSensoryFrame pairs (the classic layout of the semantic rawlog of `spf localize`), which
// CRawlog, rawlog-edit and pf-localization read. Written to "<path>.partial" and renamed on
// close(), so a failed or interrupted run never leaves a truncated file under the requested
// name.

#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/serialization/CSerializable.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace spf
{
class RawlogWriter
{
   public:
	/** Opens "<path>.partial" for writing (gzip level `compressionLevel`, 0-9). Throws
	 * spf::Error if it cannot be created. */
	explicit RawlogWriter(const std::string& path, int compressionLevel = 1);
	RawlogWriter(const RawlogWriter&) = delete;
	RawlogWriter& operator=(const RawlogWriter&) = delete;
	/** Removes the partial file if close() was not reached. */
	~RawlogWriter();

	/** Serializes `obj` into memory and writes it to the gzip stream in one piece (MRPT writes
	 * images element by element; per-element gzip writes would dominate the time). */
	void write(const mrpt::serialization::CSerializable& obj);
	/** Flushes and renames the file to its final name. Throws spf::Error on failure. */
	void close();

	std::size_t count() const { return m_count; }
	const std::string& path() const { return m_path; }

   private:
	std::string m_path, m_partial;
	std::unique_ptr<mrpt::io::CFileGZOutputStream> m_out;
	std::vector<std::uint8_t> m_buffer;	 //!< one object's bytes; its capacity is kept
	std::size_t m_count = 0;
	bool m_closed = false;
};
}  // namespace spf
