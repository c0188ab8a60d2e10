#pragma once
// Strict reads of ini-style options (MRPT CConfigFileBase): MRPT's read_double turns "x" into
// 0 and read_bool "perhaps" into false without a word. These refuse anything that is not a
// whole number / a boolean, naming the key, and keep the current value when the key is absent.

#include <mrpt/config/CConfigFileBase.h>

#include <string>

namespace spf
{
/** A finite or non-finite number as written ("1e-3", ".nan" and "inf" parse; range checks are
 * the options' validate()). Throws spf::Error("KEY: not a number: 'TEXT'"). */
double readNumber(const mrpt::config::CConfigFileBase& source, const std::string& section, const std::string& key,
	double current);

/** true/false, yes/no, on/off, 1/0. Throws spf::Error("KEY: not a boolean: 'TEXT'"). */
bool readBoolean(const mrpt::config::CConfigFileBase& source, const std::string& section, const std::string& key,
	bool current);
}  // namespace spf
