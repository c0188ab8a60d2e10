#pragma once
// What a caught exception says, fit for a user's error message: MRPT wraps exceptions thrown
// inside its calls (deserialisation, config readers) with a call-stack banner
// ("==== MRPT exception ====", source paths, line numbers); this gives back the original
// message alone, and the reason for std::bad_alloc (which says only "std::bad_alloc").

#include <exception>
#include <string>

namespace spf
{
/** One line: the original message of `e` (MRPT's wrapper and source locations stripped). */
std::string exceptionText(const std::exception& e);
}  // namespace spf
