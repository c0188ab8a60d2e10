// The hypothesis mechanisms and options the filter no longer has are gone from the code, the
// shipped configurations and the documentation, so that no reader is told of a key that is
// refused.

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

TEST_CASE("Removed localiser keys appear in no config, doc or source", "[localization]")
{
	const std::vector<std::string> removed = {"switch_threshold", "switch_memory_s", "switch_semantic_margin",
		"corridor_share", "reverse_fraction", "heading_align_travel_m", "heading_align_sigma_deg",
		"landmarks_after_heading", "along_log_weight", "max_corridors", "particles_min", "particles_max",
		"kld_bin_xy", "odometry_scale", "recoveryCorridorShare", "aliasingFraction", "along_rows", "SemanticLocalizer",
		"TLocalizerOptions"};
	std::size_t scanned = 0;
	for (const char* dir : {"cfg", "docs", "libspf", "apps"})
		for (const auto& e : fs::recursive_directory_iterator(fs::path(SPF_SOURCE_DIR) / dir))
		{
			if (!e.is_regular_file()) continue;
			const auto ext = e.path().extension().string();
			if (ext != ".yaml" && ext != ".md" && ext != ".h" && ext != ".cpp") continue;
			std::ifstream in(e.path());
			std::stringstream ss;
			ss << in.rdbuf();
			const std::string text = ss.str();
			++scanned;
			for (const auto& key : removed)
			{
				INFO(e.path().string() << " mentions " << key);
				CHECK(text.find(key) == std::string::npos);
			}
		}
	CHECK(scanned > 100);
}
