#pragma once
// A text output written as a whole or not at all: the content goes to "<path>.partial" (as
// RawlogWriter does), is flushed and checked, and only then renamed to <path>. A full disk,
// a write error or an exception before commit() leaves no file under the final name (and
// removes the partial one); a killed process leaves at most the ".partial" file.
// Targets that are not regular files (/dev/stdout, /dev/null, a FIFO) are written directly,
// every write still checked.
//
//   AtomicFile f(path);            // throws spf::Error if the directory is not writable
//   f.stream() << ...;
//   f.commit();                    // throws spf::Error "PATH: write error (disk full?)"

#include <cstddef>
#include <fstream>
#include <string>

namespace spf
{
class AtomicFile
{
   public:
	explicit AtomicFile(std::string path);
	AtomicFile(const AtomicFile&) = delete;
	AtomicFile& operator=(const AtomicFile&) = delete;
	~AtomicFile();

	std::ostream& stream() { return m_out; }
	/** Flushes, checks every write, closes and renames. */
	void commit();
	const std::string& path() const { return m_path; }

   private:
	std::string m_path, m_tmp;
	std::ofstream m_out;
	bool m_committed = false;
};

/** The whole content at once, through AtomicFile. */
void writeFileAtomically(const std::string& path, const std::string& content);

/** `n` bytes gzip-compressed into `path`, with the same guarantees as AtomicFile. */
void writeGzipFileAtomically(const std::string& path, const void* data, std::size_t n, int level = 6);

/** Throws spf::Error "DIR: output directory is not writable (...)" unless a file can be created
 * in `dir` (created if missing): checked before any work is done. */
void requireWritableDirectory(const std::string& dir);
}  // namespace spf
