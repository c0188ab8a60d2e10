#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "libspf/core/Error.h"
#include "libspf/core/YamlBase.h"
#include "tests/support/TempPath.h"

namespace
{
std::string writeFile(const std::string& name, const std::string& text)
{
	const std::string path = spf::test::scratchPath(name);
	std::filesystem::create_directories(std::filesystem::path(path).parent_path());
	std::ofstream(path) << text;
	return path;
}
}  // namespace

TEST_CASE("base: the derived file's keys are laid over its base, mapping by mapping", "[core]")
{
	writeFile("cfg/base.yaml",
		"frontend:\n  type: lidar\n  labelling: {max_range: 4.0, unknown_class: drop}\n"
		"likelihood: {sigma_obs: 0.05, lambda_h: 0.5}\nrecovery: {}\nlist: [1, 2, 3]\n");
	const std::string derived = writeFile("cfg/ablation/x.yaml",
		"base: ../base.yaml\nfrontend:\n  labelling:\n    classes: pole\n"
		"likelihood: {lambda_h: 2}\nrecovery: {enabled: false}\nlist: [9]\nextra: 1\n");
	const YAML::Node n = spf::loadYamlWithBase(derived);
	CHECK_FALSE(n["base"]);
	CHECK(n["frontend"]["type"].as<std::string>() == "lidar");
	CHECK(n["frontend"]["labelling"]["max_range"].as<double>() == 4.0);
	CHECK(n["frontend"]["labelling"]["unknown_class"].as<std::string>() == "drop");
	CHECK(n["frontend"]["labelling"]["classes"].as<std::string>() == "pole");
	CHECK(n["likelihood"]["sigma_obs"].as<double>() == 0.05);
	CHECK(n["likelihood"]["lambda_h"].as<double>() == 2);
	CHECK(n["recovery"]["enabled"].as<bool>() == false);
	REQUIRE(n["list"].size() == 1);	 // sequences replace
	CHECK(n["list"][0].as<int>() == 9);
	CHECK(n["extra"].as<int>() == 1);
	CHECK(n.size() == 5);

	// Chains resolve relative to each file; a file without base loads as it is.
	const std::string second = writeFile("cfg/ablation/y.yaml", "base: x.yaml\nlikelihood: {lambda_m: 3}\n");
	const YAML::Node m = spf::loadYamlWithBase(second);
	CHECK(m["likelihood"]["lambda_h"].as<double>() == 2);
	CHECK(m["likelihood"]["lambda_m"].as<double>() == 3);
	CHECK(m["likelihood"]["sigma_obs"].as<double>() == 0.05);
	CHECK(spf::loadYamlWithBase(spf::test::scratchPath("cfg/base.yaml"))["list"].size() == 3);
}

TEST_CASE("base: missing files, cycles and bad values are errors naming the file", "[core]")
{
	using Catch::Matchers::Contains;
	const std::string missing = writeFile("bad/missing.yaml", "base: nowhere.yaml\n");
	CHECK_THROWS_WITH(spf::loadYamlWithBase(missing), Contains("nowhere.yaml") && Contains("not found"));
	const std::string a = writeFile("bad/a.yaml", "base: b.yaml\nk: 1\n");
	writeFile("bad/b.yaml", "base: a.yaml\n");
	CHECK_THROWS_WITH(spf::loadYamlWithBase(a), Contains("cycle"));
	const std::string seq = writeFile("bad/seq.yaml", "base: [x]\n");
	CHECK_THROWS_WITH(spf::loadYamlWithBase(seq), Contains("seq.yaml") && Contains("'base'"));
	const std::string notMap = writeFile("bad/list.yaml", "- 1\n");
	CHECK_THROWS_AS(spf::loadYamlWithBase(notMap), spf::Error);
	const std::string broken = writeFile("bad/broken.yaml", "a: [1,\n");
	CHECK_THROWS_WITH(spf::loadYamlWithBase(broken), Contains("invalid YAML"));
	// A top-level key that is a mapping (YAML's '? ' form, found by fuzz_localizer_config), in
	// a file with a base and in the localiser's own check of its sections.
	const std::string complexKey = writeFile("bad/complex.yaml", "base: ../cfg/base.yaml\n?  hold_s: 0.5\n");
	CHECK_THROWS_WITH(spf::loadYamlWithBase(complexKey), Contains("complex.yaml") && Contains("a key must be plain text"));
	// A base whose name the system refuses (longer than a file name may be; found by
	// fuzz_camera_config): not found, as spf::Error, not std::filesystem's exception.
	const std::string longName = writeFile("bad/long.yaml", "base: " + std::string(300, 'u') + ".yaml\n");
	CHECK_THROWS_AS(spf::loadYamlWithBase(longName), spf::Error);
	CHECK_THROWS_WITH(spf::loadYamlWithBase(longName), Contains("uuuu.yaml") && Contains("not found"));
}

TEST_CASE("The ablation configs of the repository resolve onto their bases", "[core]")
{
	const std::filesystem::path dir = std::filesystem::path(SPF_SOURCE_DIR) / "cfg" / "ablation";
	int files = 0;
	for (const auto& e : std::filesystem::directory_iterator(dir))
	{
		if (e.path().extension() != ".yaml") continue;
		const YAML::Node n = spf::loadYamlWithBase(e.path().string());
		INFO(e.path());
		CHECK(n["frontend"]["type"]);
		CHECK(n["likelihood"]["sigma_obs"]);
		++files;
	}
	CHECK(files >= 7);
}
