// data.csv of dataset folders (spf import), rows collected as --skip-bad does.
#include <filesystem>

#include "FuzzSupport.h"
#include "libspf/io/DatasetReader.h"

SPF_FUZZ_TARGET(dataset_csv)
{
	static const std::string dir = "/tmp/spf-fuzz-dataset-" + std::to_string(::getpid());
	static const bool made = std::filesystem::create_directories(dir) || true;
	(void)made;
	const std::string csv = dir + "/data.csv";
	std::ofstream(csv, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), std::streamsize(size));
	return spf::fuzz::expectOnlySpfErrors([&] { spf::DatasetReader reader(dir, false); });
}
