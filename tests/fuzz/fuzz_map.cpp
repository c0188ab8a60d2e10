// Semantic wall map files (spf map info, localize --map): MRPT deserialisation of the map.
#include "FuzzSupport.h"
#include "libspf/Registration.h"
#include "libspf/map/CSemanticWallMap.h"

SPF_FUZZ_TARGET(map)
{
	static const bool registered = (spf::registerAllClasses(), true);
	(void)registered;
	const auto path = spf::fuzz::asFile(data, size, ".spfmap");
	return spf::fuzz::expectOnlySpfErrors([&] { spf::CSemanticWallMap::loadFromFile(path); });
}
