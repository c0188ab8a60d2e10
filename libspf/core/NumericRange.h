#pragma once
// The stated valid range of a numeric option or command-line value. NaN and infinities are
// never inside a range: every value the tools accept is a finite number in its range.
//
//   checkRange(v, NumericRange::open(0, 100), "likelihood.gps_sigma");   // throws spf::Error

#include <string>
#include <utility>

namespace spf
{
struct NumericRange
{
	double lo, hi;
	bool loOpen = false, hiOpen = false;

	static NumericRange closed(double lo, double hi) { return {lo, hi, false, false}; }
	static NumericRange open(double lo, double hi) { return {lo, hi, true, true}; }
	/** (lo, hi] */
	static NumericRange leftOpen(double lo, double hi) { return {lo, hi, true, false}; }
	/** [lo, hi) */
	static NumericRange rightOpen(double lo, double hi) { return {lo, hi, false, true}; }
	/** Any finite value. */
	static NumericRange finite();
	/** [lo, any finite value] */
	static NumericRange atLeast(double lo);
	/** (lo, any finite value] */
	static NumericRange above(double lo);

	bool contains(double v) const;
	/** e.g. "(0, 100]" or "a finite number". */
	std::string text() const;
};

/** Throws spf::Error "WHAT: VALUE is outside RANGE" (or "is not a finite number"). */
void checkRange(double value, const NumericRange& range, const std::string& what);

/** The checks of an options struct's validate(): a condition and the sentence that states it,
 * or a value and the range it must lie in (finite, NaN never is); the component's name goes in
 * front of the message of the spf::Error thrown.
 *
 *   const OptionCheck require("gps");
 *   require(lo <= hi, "need lo <= hi");                                     // "gps: need lo <= hi"
 *   require(bias_tau_s, NumericRange::open(0, 1e6), "bias_tau_s must be in (0, 1e6) s");
 */
class OptionCheck
{
   public:
	explicit OptionCheck(std::string component) : m_prefix(std::move(component) + ": ") {}
	void operator()(bool ok, const std::string& what) const;
	void operator()(double value, const NumericRange& range, const std::string& what) const
	{
		(*this)(range.contains(value), what);
	}

   private:
	std::string m_prefix;
};

/** A text that is a number (as strtod reads it: decimal or hex, nan, inf, 1e999) but not a
 * finite one, e.g. "nan", ".inf", "1e400": config and command-line values are refused for
 * that alone, before any range is known. */
bool isNonFiniteNumber(const std::string& text);

/** A decimal number (no hex, no nan/inf), the whole text, finite: false for "0x10", "1e400". */
bool parseDecimal(const std::string& text, double& value);
}  // namespace spf
