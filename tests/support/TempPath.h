#pragma once
// Test helper: scratch files in a directory of their own per test process.
//
// CTest runs every test case of an executable as a separate process, in parallel. Two processes
// writing a fixture under the same name race: one truncates the file while the other reads it.
// A per-process directory makes every name private; it is removed when the process ends
// (set SPF_KEEP_TEST_FILES=1 to keep it for inspection).

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

namespace spf::test
{
namespace detail
{
struct ScratchDirectory
{
	std::filesystem::path path;
	ScratchDirectory()
		: path(std::filesystem::path(SPF_BINARY_DIR) / "scratch" / std::to_string(::getpid()))
	{
		std::filesystem::remove_all(path);	// a leftover of an earlier process with the same pid
		std::filesystem::create_directories(path);
	}
	~ScratchDirectory()
	{
		if (std::getenv("SPF_KEEP_TEST_FILES")) return;
		std::error_code ignored;
		std::filesystem::remove_all(path, ignored);
	}
	ScratchDirectory(const ScratchDirectory&) = delete;
	ScratchDirectory& operator=(const ScratchDirectory&) = delete;
};
}  // namespace detail

/** This process's scratch directory (created on first use). */
inline const std::filesystem::path& scratchDir()
{
	static const detail::ScratchDirectory dir;
	return dir.path;
}

/** A path for `name` inside this process's scratch directory. */
inline std::string scratchPath(const std::string& name) { return (scratchDir() / name).string(); }
}  // namespace spf::test
