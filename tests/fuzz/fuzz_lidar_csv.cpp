// LiDAR CSV files of dataset folders.
#include "FuzzSupport.h"
#include "libspf/io/LidarCsv.h"

SPF_FUZZ_TARGET(lidar_csv)
{
	const auto path = spf::fuzz::asFile(data, size, ".csv");
	return spf::fuzz::expectOnlySpfErrors([&] { spf::readLidarCsv(path); });
}
