#include "libspf/core/ExceptionText.h"

#include <mrpt/core/exceptions.h>

#include <new>

namespace spf
{
std::string exceptionText(const std::exception& e)
{
	if (dynamic_cast<const std::bad_alloc*>(&e))
		return "out of memory (a size or count in the input is far larger than the data)";
	std::string s;
	if (const auto* m = dynamic_cast<const mrpt::ExceptionWithCallBackBase*>(&e)) s = m->originalWhat;
	else s = e.what();
	// MRPT's THROW_EXCEPTION prefixes "file:line: [function] " and may span lines: keep the
	// first line that is not the banner, without the source location.
	std::string line;
	std::size_t start = 0;
	while (start <= s.size())
	{
		const auto end = s.find('\n', start);
		line = s.substr(start, end == std::string::npos ? std::string::npos : end - start);
		if (!line.empty() && line.find("==== MRPT exception") == std::string::npos) break;
		if (end == std::string::npos) break;
		start = end + 1;
	}
	if (const auto bracket = line.find("] "); bracket != std::string::npos && line.find(':') < bracket &&
											   (line.find(".cpp:") != std::string::npos || line.find(".h:") != std::string::npos))
		line = line.substr(bracket + 2);
	return line;
}
}  // namespace spf
