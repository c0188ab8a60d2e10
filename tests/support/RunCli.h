#pragma once
// Test helper: runs the built `spf` executable (SPF_CLI) as a process.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <memory>
#include <string>

namespace spf::test
{
struct CliResult
{
	int exitCode = -1;
	std::string output;	 //!< stdout, plus stderr when merged
};

/** `spf <args>`; stderr is merged into the output unless `mergeStderr` is false (then it
 * goes to the test's own stderr). */
inline CliResult runCli(const std::string& args, bool mergeStderr = true)
{
	const std::string cmd = std::string(SPF_CLI) + " " + args + (mergeStderr ? " 2>&1" : "");
	std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), &pclose);
	CliResult r;
	if (!p) return r;
	std::array<char, 4096> buf{};
	while (std::fgets(buf.data(), buf.size(), p.get())) r.output += buf.data();
	const int status = pclose(p.release());
	r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
	return r;
}
}  // namespace spf::test
