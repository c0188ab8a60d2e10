#include <catch2/catch.hpp>
#include <yaml-cpp/yaml.h>

#include "libspf/core/Error.h"
#include "libspf/localization/TLocalizerOptions.h"

TEST_CASE("Localizer options: the aliasing, motion and recovery keys land in their fields", "[localization]")
{
	const YAML::Node cfg = YAML::Load(
		"motion: {odometry_scale: 0.96, a1: 0.1}\n"
		"aliasing: {fraction: 0.1, log_weight: -10, along_log_weight: -2.5, along_rows: false}\n"
		"recovery: {threshold: 9, corridor_share: 0.5, median: true, fraction: 0.4}\n");
	spf::TLocalizerOptions o;
	CHECK(o.odometryScale == 1.0);
	CHECK(o.aliasingAlongLogWeight == o.aliasingLogWeight);	 // the same by default
	o.loadFromYaml(cfg, "test.yaml");
	CHECK(o.odometryScale == 0.96);
	CHECK(o.motion.gaussianModel.a1 == 0.1);
	CHECK(o.aliasingFraction == 0.1);
	CHECK(o.aliasingLogWeight == -10.0);
	CHECK(o.aliasingAlongLogWeight == -2.5);
	CHECK_FALSE(o.aliasingAlong);
	CHECK(o.recoveryThreshold == 9.0);
	CHECK(o.recoveryCorridorShare == 0.5);
	CHECK(o.recoveryMedian);
	CHECK(o.recoveryFraction == 0.4);

	spf::TLocalizerOptions bad;
	CHECK_THROWS_AS(bad.loadFromYaml(YAML::Load("motion: {odometry_scale: 3}"), "x.yaml"), spf::Error);
	CHECK_THROWS_AS(bad.loadFromYaml(YAML::Load("recovery: {corridor_share: 1.5}"), "x.yaml"), spf::Error);
	CHECK_THROWS_AS(bad.loadFromYaml(YAML::Load("recovery: {fraction: 0.8}"), "x.yaml"), spf::Error);
}
