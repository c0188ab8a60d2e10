#pragma once
// Existence checks for paths that come from files and the command line. std::filesystem's
// throwing overloads turn e.g. a name longer than the system allows into a filesystem_error;
// these answer "no" instead, so that the caller's own error names the path and what it is.
#include <filesystem>
#include <system_error>

namespace spf
{
inline bool pathExists(const std::filesystem::path& p) noexcept
{
	std::error_code ec;
	return std::filesystem::exists(p, ec);
}

inline bool isRegularFile(const std::filesystem::path& p) noexcept
{
	std::error_code ec;
	return std::filesystem::is_regular_file(p, ec);
}

inline bool isDirectory(const std::filesystem::path& p) noexcept
{
	std::error_code ec;
	return std::filesystem::is_directory(p, ec);
}
}  // namespace spf
