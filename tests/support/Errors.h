#pragma once
// Test helper: the message of the spf::Error a call throws, so tests can check that the
// message names the file, the feature and the reason.

#include <string>

#include "libspf/core/Error.h"

namespace spf::test
{
/** The what() of the spf::Error thrown by f(), or "" if f() returned normally. */
template <typename F>
std::string errorOf(F&& f)
{
	try
	{
		f();
	}
	catch (const spf::Error& e)
	{
		return e.what();
	}
	return "";
}

inline bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }
}  // namespace spf::test
