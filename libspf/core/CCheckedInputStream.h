#pragma once
// The bytes of an MRPT object file (a rawlog or a map; gzip or plain), as an MRPT stream that MRPT's deserialisation reads
// from, checked before anything is deserialised:
//  - a first pass decompresses the whole file (the gzip CRC and length trailer are verified:
//    a gzip file missing its last bytes is an error) and learns its size;
//  - the length fields that MRPT allocates from before it reads the data (the beam count of a
//    2D range scan, the observation count of a sensory frame, the sensor-label lengths of
//    scans, odometry and GPS observations) are located in that pass and compared with what
//    the file still holds; the first field that asks for more is remembered, and a read that
//    reaches it throws (see defect()) instead of letting MRPT allocate gigabytes for it;
//  - no read goes past the end of the data.
// Reading through this stream, a corrupt length is an error naming the byte offset and the
// field, and a cut file is told apart from a clean end (see position()).

#include <mrpt/io/CStream.h>

#include <cstdint>
#include <optional>
#include <string>

namespace spf
{
class CCheckedInputStream : public mrpt::io::CStream
{
   public:
	/** A length field that asks for more bytes than follow it. */
	struct Defect
	{
		std::uint64_t offset = 0;  //!< byte offset of the field in the (decompressed) data
		std::string what;  //!< e.g. "2D range scan beam count 1073741824 needs 5368709145 bytes, 60123 remain"
	};

	/** Opens and checks `path`. Throws spf::Error for an unreadable file or corrupt/truncated
	 * gzip data (naming the file and the decompressed offset where it stopped). */
	explicit CCheckedInputStream(const std::string& path);
	~CCheckedInputStream() override;

	size_t Read(void* buf, size_t count) override;
	size_t Write(const void*, size_t) override;
	uint64_t Seek(int64_t offset, TSeekOrigin origin = sFromBeginning) override;
	uint64_t getTotalBytesCount() const override { return m_size; }
	uint64_t getPosition() const override { return m_pos; }

	/** The first corrupt length field, if any. */
	const std::optional<Defect>& defect() const { return m_defect; }
	/** True once a read has stopped at the defect (the read threw). */
	bool defectReached() const { return m_defectReached; }
	bool compressed() const { return m_compressed; }

   private:
	void scan(const std::string& path);

	void* m_gz = nullptr;  // gzFile
	std::uint64_t m_size = 0, m_pos = 0;
	bool m_compressed = false;
	std::optional<Defect> m_defect;
	bool m_defectReached = false;
};
}  // namespace spf
