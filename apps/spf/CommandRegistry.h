#pragma once
// Each apps/spf/cmd_*.cpp adds its subcommands to the `spf` app through this registry,
// so subcommand groups stay in their own files and main() never has to change.
//
//   static void setupMapCommands(CLI::App& app) { auto* map = app.add_subcommand("map", ...); ... }
//   SPF_REGISTER_COMMANDS(setupMapCommands)
//
// Subcommand callbacks report failure by throwing (spf::Error or any std::exception):
// main() prints "error: <message>" and exits with code 1.

#include <CLI/CLI.hpp>

#include <functional>
#include <vector>

namespace spf::cli
{
using CommandSetup = std::function<void(CLI::App&)>;

std::vector<CommandSetup>& commandSetups();

inline bool registerCommands(CommandSetup setup)
{
	commandSetups().push_back(std::move(setup));
	return true;
}
}  // namespace spf::cli

#define SPF_CLI_CONCAT_INNER(a, b) a##b
#define SPF_CLI_CONCAT(a, b) SPF_CLI_CONCAT_INNER(a, b)
#define SPF_REGISTER_COMMANDS(fn)                                                    \
	namespace                                                                        \
	{                                                                                \
	[[maybe_unused]] const bool SPF_CLI_CONCAT(spf_cli_registered_, __LINE__) = \
		::spf::cli::registerCommands(fn);                                            \
	}
