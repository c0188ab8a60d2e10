// tools/lidar_false_positives.py on hand-made eval-lidar detection dumps whose census, ceilings
// and post/trunk separation are known.

#include <catch2/catch.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;

namespace
{
// Two rows 2.5 m apart (x = 0 and 2.5), three landmarks each 1.4 m apart along y, the third of
// each row a post. Frames 1-3 and 60-62 (two passes): every landmark detected (true), an
// unsurveyed object on row 0 half-way between two trunks (false, seen in all six frames); frame 5:
// a tuft in the corridor (false, once); frame 7: something outside the survey (false, once).
// `rtkMiss`: at the RTK reference the trunk at (0, 0) of frame 1 is beyond the gate.
void writeDump(const fs::path& path, bool rtkMiss)
{
	std::ofstream f(path);
	f << "index,kind,wx,wy,sx,sy,cls,counted,status,npts,diam,lm\n";
	const double lx[] = {0, 0, 0, 2.5, 2.5, 2.5}, ly[] = {0, 1.4, 2.8, 0, 1.4, 2.8};
	auto det = [&](int frame, double wx, double wy, int k, int counted, int status, double diam, int lm) {
		f << frame << ",det," << wx << "," << wy << "," << 1.0 + 0.01 * k << "," << 0.01 * k << ",-," << counted << ","
		  << status << ",5," << diam << "," << lm << "\n";
	};
	for (int frame : {1, 2, 3, 60, 61, 62})
	{
		for (int i = 0; i < 6; ++i)
		{
			const bool post = i % 3 == 2;
			det(frame, lx[i], ly[i], i, 1, rtkMiss && frame == 1 && i == 0 ? 0 : 1, post ? 0.10 : 0.05, i);
		}
		det(frame, 0.0, 0.7, 6, 1, 0, 0.05, -1);
		for (int i = 0; i < 6; ++i)
			f << frame << ",ref," << lx[i] << "," << ly[i] << ",1,0," << (i % 3 == 2 ? "pole" : "trunk") << ",3,1,0,0," << i
			  << "\n";
	}
	det(5, 1.25, 0.7, 7, 1, 0, 0.05, -1);
	det(7, 10.0, 10.0, 8, 0, 0, 0.05, -1);
}

std::string run(const std::string& cmd)
{
	std::unique_ptr<FILE, int (*)(FILE*)> p(popen((cmd + " 2>&1").c_str(), "r"), &pclose);
	REQUIRE(p);
	std::string out;
	std::array<char, 4096> buf{};
	while (std::fgets(buf.data(), buf.size(), p.get())) out += buf.data();
	return out;
}
}  // namespace

TEST_CASE("tools/lidar_false_positives.py: census, precision ceilings, secondary precision, post/trunk AUC",
	"[frontend]")
{
	const fs::path dir = fs::temp_directory_path() / ("spf_fp_tool_" + std::to_string(getpid()));
	fs::create_directories(dir);
	writeDump(dir / "aligned.csv", false);
	writeDump(dir / "rtk.csv", true);
	const std::string src = SPF_SOURCE_DIR;
	const std::string out = run(src + "/.venv/bin/python3 " + src + "/tools/lidar_false_positives.py --aligned " +
		(dir / "aligned.csv").string() + " --rtk " + (dir / "rtk.csv").string() + " --target " +
		(dir / "aligned.csv").string());
	INFO(out);
	CHECK_THAT(out, Catch::Contains("aligned reference: 44 detections, 36 true, 8 false"));
	CHECK_THAT(out, Catch::Matches("[\\s\\S]*on a row line +6 \\(75.0 %\\): persistent, >= 2 passes 6\n[\\s\\S]*"));
	CHECK_THAT(out, Catch::Matches("[\\s\\S]*in a corridor +1 \\(12.5 %\\): transient 1\n[\\s\\S]*"));
	CHECK_THAT(out, Catch::Matches("[\\s\\S]*outside the survey hull +1 \\(12.5 %\\): transient 1\n[\\s\\S]*"));
	// 36 true against the 6 detections of the persistent unsurveyed object.
	CHECK_THAT(out, Catch::Contains("85.7 % (>= 2 passes), 85.7 % (>= 1 pass)"));
	// One of the 36 aligned matches is false at the RTK reference: 1 of 9 false positives.
	CHECK_THAT(out, Catch::Contains("1 of 9 false positives (11.1 %)"));
	CHECK_THAT(out, Catch::Contains("precision ceiling at the RTK reference: 83.3-83.3 %"));
	CHECK_THAT(out, Catch::Contains("precision 81.8 %; with the 6 false positives"));
	CHECK_THAT(out, Catch::Contains("set apart 94.7 %"));
	// Posts 10 cm, trunks 5 cm: the diameter separates them completely, the return count not at all.
	CHECK_THAT(out, Catch::Contains("diameter from the span [m]   posts 0.100 / 0.100 / 0.100 (12), trunks 0.050 / 0.050 / 0.050 (24), AUC 1.00"));
	CHECK_THAT(out, Catch::Matches("[\\s\\S]*returns +posts 5.000 / 5.000 / 5.000 \\(12\\), trunks 5.000 / 5.000 / 5.000 \\(24\\), AUC 0.50\n[\\s\\S]*"));
	fs::remove_all(dir);
}
