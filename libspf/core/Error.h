#pragma once
// The library's one exception type: the message names the file, line or feature at fault.

#include <stdexcept>
#include <string>

namespace spf
{
class Error : public std::runtime_error
{
   public:
	using std::runtime_error::runtime_error;
};
}  // namespace spf
