#include "libspf/core/Registration.h"

#include <mrpt/core/initializer.h>
#include <mrpt/rtti/CObject.h>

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
}
}  // namespace

void registerAllClasses() { registerClassesOnce(); }
}  // namespace spf

MRPT_INITIALIZER(spf_register_classes) { spf::registerAllClasses(); }
