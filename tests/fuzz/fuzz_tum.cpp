// TUM trajectory files (spf eval --ref/--est, ground truth).
#include "FuzzSupport.h"
#include "libspf/io/TumTrajectory.h"

SPF_FUZZ_TARGET(tum)
{
	const auto path = spf::fuzz::asFile(data, size, ".tum");
	return spf::fuzz::expectOnlySpfErrors([&] { spf::readTum(path); });
}
