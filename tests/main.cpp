#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "libspf/Registration.h"

int main(int argc, char* argv[])
{
	// Force the library's class registrations into every test binary (--as-needed).
	spf::registerAllClasses();
	return Catch::Session().run(argc, argv);
}
