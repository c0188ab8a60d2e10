// Replays every input of tests/fuzz/corpus/<harness>/ (the seeds and every input a fuzzing
// run found worth keeping, crashes included as regression inputs) through its harness, in
// the ordinary test build: a parser that crashes, or fails with anything but spf::Error, on
// one of them fails here.

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "FuzzSupport.h"

namespace fs = std::filesystem;

TEST_CASE("fuzz corpus: every harness has seeds, and every seed and regression input is handled", "[fuzz]")
{
	const fs::path corpus = fs::path(SPF_SOURCE_DIR) / "tests/fuzz/corpus";
	REQUIRE(spf::fuzz::targets().size() >= 9);
	for (const auto& [name, target] : spf::fuzz::targets())
	{
		DYNAMIC_SECTION(name)
		{
			const fs::path dir = corpus / name;
			REQUIRE(fs::is_directory(dir));
			std::size_t inputs = 0;
			const auto acceptedBefore = spf::fuzz::acceptedInputs();
			for (const auto& entry : fs::directory_iterator(dir))
			{
				if (!entry.is_regular_file()) continue;
				std::ifstream in(entry.path(), std::ios::binary);
				const std::vector<std::uint8_t> bytes(
					(std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
				INFO(entry.path().string());
				CHECK_NOTHROW(target(bytes.data(), bytes.size()));
				++inputs;
			}
			CHECK(inputs >= 2);
			// At least one seed is a valid file that the parser reads through.
			CHECK(spf::fuzz::acceptedInputs() > acceptedBefore);
		}
	}
}
