// Outputs that cannot be written and TUM values that are numbers but not sensible ones: each is
// an error naming the file or line, never a silently wrong result or a lost file. (The dataset
// folder and command-line values of spf import: test_ImportCli.cpp.)

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "SyntheticDataset.h"
#include "libspf/core/AtomicFile.h"
#include "libspf/core/Error.h"
#include "libspf/io/TumTrajectory.h"
#include "tests/support/Errors.h"
#include "tests/support/TempPath.h"

using namespace spf::test;

TEST_CASE("outputs: a full device is an error, never a silently lost file", "[io]")
{
	if (!std::filesystem::exists("/dev/full")) return;  // Linux only
	auto d = lShapedDataset("devfull", 4, 2, 4);
	d.write();
	const auto r = runCli("import " + quote(d.dir) + " -o " + quote(d.dir + "/out.rawlog") +
		" --origin 53.2681,-0.5244 --odom-yaw-offset 0 --gt /dev/full");
	INFO(r.err);
	CHECK(r.exitCode == 1);
	CHECK(r.err.find("error: /dev/full: write error") != std::string::npos);
	CHECK(spf::test::errorOf([] { spf::writeTum("/dev/full", {spf::TumPose::planar(1, 0, 0, 0)}); })
			  .find("/dev/full: write error") != std::string::npos);
}

TEST_CASE("outputs: AtomicFile leaves nothing under the final name until commit", "[io]")
{
	const std::string path = scratchPath("atomic_") + "out.txt";
	std::filesystem::remove(path);
	{
		spf::AtomicFile f(path);
		f.stream() << "partial content";
		CHECK_FALSE(std::filesystem::exists(path));
		CHECK(std::filesystem::exists(path + ".partial"));
	}  // not committed: as if the writer failed
	CHECK_FALSE(std::filesystem::exists(path));
	CHECK_FALSE(std::filesystem::exists(path + ".partial"));
	spf::writeFileAtomically(path, "whole");
	CHECK(slurp(path) == "whole");
	CHECK_FALSE(std::filesystem::exists(path + ".partial"));
	// An output directory that cannot exist (below a regular file) is a clear error.
	CHECK(spf::test::errorOf([&] { spf::requireWritableDirectory(path + "/sub"); }).find(path + "/sub") !=
		  std::string::npos);
}

TEST_CASE("outputs: a commit that cannot rename into place says why and leaves no partial file", "[io]")
{
	const std::string path = scratchPath("atomic_rename_") + "out.txt";
	std::filesystem::remove_all(path);
	spf::AtomicFile f(path);
	f.stream() << "content";
	// The final name became a non-empty directory while the file was written.
	std::filesystem::create_directories(path + "/inside");
	const std::string err = spf::test::errorOf([&] { f.commit(); });
	CHECK(err.find(path + ": cannot rename the written file into place") != std::string::npos);
	CHECK(err.find("(Success)") == std::string::npos);
	CHECK_FALSE(std::filesystem::exists(path + ".partial"));
	std::filesystem::remove_all(path);
}

TEST_CASE("TUM files: shuffled lines, positions of 1e300 and hex values are refused with the line", "[io]")
{
	const std::string path = scratchPath("tumvalues_") + "t.tum";
	std::ofstream(path) << "1 0 0 0 0 0 0 1\n3 2 0 0 0 0 0 1\n2 1 0 0 0 0 0 1\n";
	CHECK(spf::test::errorOf([&] { spf::readTum(path); }).find(path + ":3: timestamp 2") != std::string::npos);
	std::ofstream(path) << "1 0 0 0 0 0 0 1\n2 1e300 0 0 0 0 0 1\n";
	CHECK(spf::test::errorOf([&] { spf::readTum(path); }).find(path + ":2: position") != std::string::npos);
	std::ofstream(path) << "1 0 0 0 0 0 0 1\n2 0x10 0 0 0 0 0 1\n";
	CHECK(spf::test::errorOf([&] { spf::readTum(path); }).find("not a decimal number") != std::string::npos);
}
