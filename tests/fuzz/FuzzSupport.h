#pragma once
// Shared by the fuzz harnesses: the input as a file (the parsers read files), and the rule
// that a parser may only fail with spf::Error. Any other exception that escapes is a finding
// (a bare library message would reach the user), as are crashes, leaks and undefined
// behaviour (ASan + UBSan).
//
// Each harness is written once, as SPF_FUZZ_TARGET(name) { ... }:
//  - built with SPF_LIBFUZZER (tests/fuzz/CMakeLists.txt, clang): libFuzzer's entry point,
//    one executable per harness, fuzzed by scripts/fuzz.sh; a finding aborts;
//  - in the test suite (test_fuzz): registered by name, and test_FuzzCorpus.cpp replays every
//    input of tests/fuzz/corpus/<name>/ through it; a finding fails the test.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>

#include "libspf/core/Error.h"
#include "libspf/core/ExceptionText.h"

namespace spf::fuzz
{
/** A per-process scratch file holding `data` (rewritten on each call), with this suffix. */
inline std::string asFile(const std::uint8_t* data, std::size_t size, const std::string& suffix)
{
	const std::string path = "/tmp/spf-fuzz-" + std::to_string(::getpid()) + suffix;
	std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), std::streamsize(size));
	return path;
}

/** What a harness reports in the test suite instead of aborting. */
struct Finding : std::runtime_error
{
	using std::runtime_error::runtime_error;
};

/** The inputs that a parser accepted (f() returned) in this process: the corpus test checks
 * that each harness's seeds get through, so a harness that never reaches its parser fails. */
inline std::size_t& acceptedInputs()
{
	static std::size_t n = 0;
	return n;
}

/** Runs f(); spf::Error is the expected way to refuse an input, anything else is a finding. */
template <typename F>
int expectOnlySpfErrors(F&& f)
{
	try
	{
		f();
		++acceptedInputs();
	}
	catch (const spf::Error&)
	{
	}
	catch (const std::exception& e)
	{
		const std::string msg = "an exception other than spf::Error escaped: " + exceptionText(e);
#ifdef SPF_LIBFUZZER
		std::fprintf(stderr, "finding: %s\n", msg.c_str());
		std::abort();
#else
		throw Finding(msg);
#endif
	}
	return 0;
}

using Target = std::function<int(const std::uint8_t*, std::size_t)>;
inline std::map<std::string, Target>& targets()
{
	static std::map<std::string, Target> t;
	return t;
}
inline bool registerTarget(const std::string& name, Target t)
{
	targets()[name] = std::move(t);
	return true;
}
}  // namespace spf::fuzz

#ifdef SPF_LIBFUZZER
#define SPF_FUZZ_TARGET(name) extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
#else
#define SPF_FUZZ_TARGET(name)                                                                       \
	static int spf_fuzz_##name(const std::uint8_t* data, std::size_t size);                         \
	[[maybe_unused]] static const bool spf_fuzz_registered_##name =                                 \
		spf::fuzz::registerTarget(#name, spf_fuzz_##name);                                          \
	static int spf_fuzz_##name(const std::uint8_t* data, std::size_t size)
#endif
