#include <catch2/catch.hpp>

#include "libspf/core/Types.h"

using spf::LandmarkClass;

TEST_CASE("Class names round-trip", "[core]")
{
	for (auto c : {LandmarkClass::Background, LandmarkClass::Trunk, LandmarkClass::Pole})
		CHECK(spf::parseClassName(spf::className(c)) == c);
	CHECK(spf::parseClassName("POST") == LandmarkClass::Pole);
	CHECK_FALSE(spf::parseClassName("vine").has_value());
}
