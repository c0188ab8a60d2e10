// spf: semantic particle-filter localisation for vineyard robots.

#include <cstdio>
#include <exception>

#include "CliRange.h"
#include "CommandRegistry.h"
#include "libspf/Registration.h"

namespace spf::cli
{
std::vector<CommandSetup>& commandSetups()
{
	static std::vector<CommandSetup> setups;
	return setups;
}
}  // namespace spf::cli

int main(int argc, char** argv)
{
	spf::registerAllClasses();

	CLI::App app{"spf: semantic particle-filter localisation for vineyard robots"};
	app.require_subcommand(1);
	app.set_version_flag("--version", "spf 0.1.0");
	for (const auto& setup : spf::cli::commandSetups()) setup(app);
	spf::cli::requireFinite(app);
	// Command-line mistakes read like every other error.
	app.failure_message([](const CLI::App*, const CLI::Error& e) {
		return "error: " + std::string(e.what()) + "\nRun with --help for more information.\n";
	});

	try
	{
		app.parse(argc, argv);
	}
	catch (const CLI::ParseError& e)
	{
		return app.exit(e);
	}
	catch (const std::exception& e)
	{
		std::fflush(stdout);
		std::fprintf(stderr, "error: %s\n", e.what());
		return 1;
	}
	return 0;
}
