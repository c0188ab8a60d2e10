#pragma once
// Command-line numbers with a stated valid range: `->check(spf::cli::inRange(...))`. CLI11's
// own CLI::Range lets NaN through; these refuse NaN, inf and anything outside the range.
// main() also refuses a non-finite value for every floating-point option (requireFinite).

#include <CLI/CLI.hpp>

#include "libspf/core/NumericRange.h"

namespace spf::cli
{
inline CLI::Validator inRange(const NumericRange& r)
{
	return CLI::Validator(
		[r](std::string& s) -> std::string {
			double v = 0;
			if (!parseDecimal(s, v)) return "'" + s + "' is not a finite decimal number";
			if (!r.contains(v)) return s + " is outside " + r.text();
			return {};
		},
		"in " + r.text());
}

/** Adds a non-finite check to every floating-point option of `app` and its subcommands. */
inline void requireFinite(CLI::App& app)
{
	const CLI::Validator finite(
		[](std::string& s) -> std::string {
			return isNonFiniteNumber(s) ? "'" + s + "' is not a finite number" : std::string();
		},
		"", "finite");
	for (CLI::Option* o : app.get_options())
		if (o->get_type_name().find("FLOAT") != std::string::npos) o->check(finite);
	for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) requireFinite(*sub);
}
}  // namespace spf::cli
