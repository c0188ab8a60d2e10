#pragma once
// Writes an observation-only MRPT rawlog (gzip): a plain sequence of serialized
// CObservation objects, which CRawlog::getActionObservationPairOrObservation, rawlog-edit and
// pf-localization read. Written to "<path>.partial" and renamed on close(), so a failed or
// interrupted import never leaves a truncated file under the requested name.

#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/serialization/CSerializable.h>

#include <memory>
#include <string>

namespace spf
{
class RawlogWriter
{
   public:
	/** Opens "<path>.partial" for writing. Throws spf::Error if it cannot be created. */
	explicit RawlogWriter(const std::string& path, int compressionLevel = 1);
	RawlogWriter(const RawlogWriter&) = delete;
	RawlogWriter& operator=(const RawlogWriter&) = delete;
	/** Removes the partial file if close() was not reached. */
	~RawlogWriter();

	void write(const mrpt::serialization::CSerializable& obj);
	/** Flushes and renames the file to its final name. Throws spf::Error on failure. */
	void close();

	std::size_t count() const { return m_count; }
	const std::string& path() const { return m_path; }

   private:
	std::string m_path, m_partial;
	std::unique_ptr<mrpt::io::CFileGZOutputStream> m_out;
	std::size_t m_count = 0;
	bool m_closed = false;
};
}  // namespace spf
