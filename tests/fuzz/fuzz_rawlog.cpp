// Rawlog frame reading (spf localize, gridmap, baselines): gzip or plain MRPT streams.
#include "FuzzSupport.h"
#include "libspf/Registration.h"
#include "libspf/io/RawlogFrameReader.h"

SPF_FUZZ_TARGET(rawlog)
{
	static const bool registered = (spf::registerAllClasses(), true);
	(void)registered;
	const auto path = spf::fuzz::asFile(data, size, ".rawlog");
	return spf::fuzz::expectOnlySpfErrors([&] {
		spf::RawlogFrameReader reader(path);
		spf::RawlogFrame f;
		while (reader.next(f))
		{
		}
	});
}
