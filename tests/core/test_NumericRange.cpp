#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "libspf/core/NumericRange.h"
#include "tests/support/Errors.h"

using spf::NumericRange;

TEST_CASE("NumericRange: bounds, NaN and infinities", "[core]")
{
	const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
	const auto r = NumericRange::leftOpen(0, 1);
	CHECK_FALSE(r.contains(0));
	CHECK(r.contains(1));
	CHECK(r.contains(0.5));
	CHECK_FALSE(r.contains(nan));
	CHECK_FALSE(NumericRange::finite().contains(inf));
	CHECK_FALSE(NumericRange::finite().contains(-inf));
	CHECK(NumericRange::finite().contains(-1e300));
	CHECK(r.text() == "(0, 1]");
	CHECK(NumericRange::rightOpen(0, 2).text() == "[0, 2)");
	CHECK(spf::test::errorOf([&] { spf::checkRange(nan, r, "filter.beta"); }) == "filter.beta: nan is not a finite number");
	CHECK(spf::test::errorOf([&] { spf::checkRange(2, r, "filter.beta"); }) == "filter.beta: 2 is outside (0, 1]");
}

TEST_CASE("NumericRange: texts that are numbers but not finite ones", "[core]")
{
	for (const char* t : {"nan", "NaN", ".nan", ".NaN", "inf", "-inf", ".inf", "-.inf", "+.Inf", "1e400", "-1e999",
			 "infinity", " nan "})
		CHECK(spf::isNonFiniteNumber(t));
	for (const char* t : {"1", "-2.5", "1e300", "0x10", "abc", "", "nano", "true"}) CHECK_FALSE(spf::isNonFiniteNumber(t));
	double v = 0;
	CHECK(spf::parseDecimal("12.5e-1", v));
	CHECK(v == 1.25);
	for (const char* t : {"0x10", "nan", "inf", "1e400", "1,5", ""}) CHECK_FALSE(spf::parseDecimal(t, v));
}

TEST_CASE("OptionCheck: the component's name before the message; a value outside its range, NaN or inf fails", "[core]")
{
	const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
	const spf::OptionCheck require("gps");
	CHECK_NOTHROW(require(true, "never"));
	CHECK(spf::test::errorOf([&] { require(false, "need a <= b"); }) == "gps: need a <= b");
	CHECK_NOTHROW(require(0.5, NumericRange::open(0, 1), "x must be in (0, 1)"));
	for (const double bad : {0.0, 1.0, nan, inf, -inf})
		CHECK(spf::test::errorOf([&] { require(bad, NumericRange::open(0, 1), "x must be in (0, 1)"); }) ==
			  "gps: x must be in (0, 1)");
	// atLeast / above: no upper bound but the largest finite value.
	CHECK(NumericRange::atLeast(0).contains(0));
	CHECK(NumericRange::atLeast(0).contains(1e308));
	CHECK_FALSE(NumericRange::atLeast(0).contains(inf));
	CHECK_FALSE(NumericRange::above(1).contains(1));
	CHECK(NumericRange::above(1).contains(1.0000001));
	CHECK_FALSE(NumericRange::above(1).contains(nan));
	CHECK(NumericRange::above(1).text() == "(1, inf)");
}
