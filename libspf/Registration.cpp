#include "libspf/Registration.h"

#include <mrpt/core/initializer.h>
#include <mrpt/rtti/CObject.h>

#include "libspf/map/CSemanticWallMap.h"
#include "libspf/obs/CObservationSemanticScan.h"

// Every serializable class of the library is registered here, in the library's single
// MRPT_INITIALIZER, so that loading the .so (LD_PRELOAD, rawlog-edit -p) is enough.

namespace spf
{
namespace
{
void registerClassesOnce()
{
	using mrpt::rtti::registerClass;
	// registerClass(CLASS_ID(spf::CSomething)); -- one line per serializable class
	registerClass(CLASS_ID(spf::CObservationSemanticScan));
	registerClass(CLASS_ID(spf::CSemanticWallMap));
}
}  // namespace

void registerAllClasses() { registerClassesOnce(); }
}  // namespace spf

MRPT_INITIALIZER(spf_register_classes) { spf::registerAllClasses(); }
