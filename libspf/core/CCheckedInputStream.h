#pragma once
// The bytes of an MRPT object file (a rawlog or a map; gzip or plain), as an MRPT stream that MRPT's deserialisation reads
// from, checked before anything is deserialised:
//  - a first pass decompresses the whole file (the gzip CRC and length trailer are verified:
//    a gzip file missing its last bytes is an error) and learns its size;
//  - during that pass an optional layout check walks the data (CCheckCursor) and names the
//    length fields MRPT allocates from before it reads what they count (claims), and the
//    places it cannot follow (refusals); at the end each claim is compared with what the file
//    still holds, and the first field that asks for more than the file holds (or that was
//    refused) is remembered: a read that reaches it throws (see defect()) instead of letting
//    MRPT allocate gigabytes for it;
//  - no read goes past the end of the data.
// Reading through this stream, a corrupt length is an error naming the byte offset and the
// field, and a cut file is told apart from a clean end (see position()).

#include <mrpt/io/CStream.h>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace spf
{
/** Sequential access to the decompressed data during the checking pass of CCheckedInputStream. */
class CCheckCursor
{
   public:
	std::uint64_t position() const { return m_pos; }
	/** Reads n bytes (into `out` if not null); false if the data ends first (the cursor is then at the end). */
	bool read(void* out, std::size_t n);
	/** True at the end of the data. */
	bool atEnd() { return !fill(1); }
	/** Skips n bytes; false if the data ends first. */
	bool skip(std::uint64_t n);
	/** Moves to the next occurrence of one of `needles` (not before the current position);
	 * its index, or -1 at the end of the data. */
	int find(const std::vector<std::string_view>& needles);

	/** The length field at `offset` (4 bytes) says that `need` bytes follow it; `value` is the
	 * field, `plausible` the largest value a real file has. Refused if it asks for more than
	 * the data holds and is implausible (a plausible one is a cut file: the reader reports it). */
	void claim(std::uint64_t offset, std::uint64_t need, std::uint64_t value, std::uint64_t plausible, std::string what);
	/** Reading the byte at `offset` is refused: the check cannot follow the data there. */
	void refuse(std::uint64_t offset, std::string what);

   private:
	friend class CCheckedInputStream;
	CCheckCursor(void* gz, std::string path) : m_gz(gz), m_path(std::move(path)) {}
	bool fill(std::size_t n);  // at least n bytes after m_head in m_buf, false at the end

	struct Claim
	{
		std::uint64_t offset, need, value, plausible;
		std::string what;
	};
	void* m_gz;	 // gzFile
	std::string m_path;
	std::string m_buf;
	std::size_t m_head = 0;	 // m_buf[m_head] is the byte at m_pos
	std::uint64_t m_pos = 0;
	bool m_end = false;
	std::vector<Claim> m_claims;
	std::optional<std::pair<std::uint64_t, std::string>> m_refusal;
};

class CCheckedInputStream : public mrpt::io::CStream
{
   public:
	/** A length field that asks for more bytes than follow it, or a place the check cannot follow. */
	struct Defect
	{
		std::uint64_t offset = 0;  //!< byte offset of the field in the (decompressed) data
		std::string what;  //!< e.g. "2D range scan beam count 1073741824 (at byte 164) needs ... bytes, only 60123 follow ..."
	};
	/** Walks the data from its first byte (claims and refusals); it may stop anywhere. */
	using LayoutCheck = std::function<void(CCheckCursor&)>;

	/** Opens and checks `path`. Throws spf::Error for an unreadable file or corrupt/truncated
	 * gzip data (naming the file and the decompressed offset where it stopped). */
	explicit CCheckedInputStream(const std::string& path, const LayoutCheck& layoutCheck = {});
	~CCheckedInputStream() override;

	size_t Read(void* buf, size_t count) override;
	size_t Write(const void*, size_t) override;
	uint64_t Seek(int64_t offset, TSeekOrigin origin = sFromBeginning) override;
	uint64_t getTotalBytesCount() const override { return m_size; }
	uint64_t getPosition() const override { return m_pos; }

	/** The first corrupt length field or refused place, if any. */
	const std::optional<Defect>& defect() const { return m_defect; }
	/** True once a read has stopped at the defect (the read threw). */
	bool defectReached() const { return m_defectReached; }
	bool compressed() const { return m_compressed; }

   private:
	void scan(const std::string& path, const LayoutCheck& layoutCheck);

	void* m_gz = nullptr;  // gzFile
	std::uint64_t m_size = 0, m_pos = 0;
	bool m_compressed = false;
	std::optional<Defect> m_defect;
	bool m_defectReached = false;
};
}  // namespace spf
