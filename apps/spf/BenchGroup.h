#pragma once
// The `spf bench` subcommand group, shared by the cmd_bench*.cpp files: whichever registers
// first creates it (registration order follows static initialisation, not the file names).

#include <CLI/CLI.hpp>

namespace spf::cli
{
inline CLI::App* benchGroup(CLI::App& app)
{
	for (CLI::App* sub : app.get_subcommands([](CLI::App* s) { return s->get_name() == "bench"; })) return sub;
	CLI::App* bench = app.add_subcommand("bench", "Benchmarks");
	bench->require_subcommand(1);
	return bench;
}
}  // namespace spf::cli
