#include "libspf/io/TumTrajectory.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include "libspf/core/Error.h"

namespace spf
{
TumPose TumPose::planar(double t, double x, double y, double yaw)
{
	TumPose p;
	p.t = t;
	p.x = x;
	p.y = y;
	p.qz = std::sin(0.5 * yaw);
	p.qw = std::cos(0.5 * yaw);
	return p;
}

double TumPose::yaw() const
{
	return std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
}

std::vector<TumPose> readTum(const std::string& path)
{
	std::ifstream in(path);
	if (!in) throw Error(path + ": cannot open TUM trajectory file");
	std::vector<TumPose> poses;
	std::string line;
	for (std::size_t lineNo = 1; std::getline(in, line); ++lineNo)
	{
		const auto first = line.find_first_not_of(" \t\r");
		if (first == std::string::npos || line[first] == '#') continue;
		std::istringstream ss(line);
		std::vector<double> v;
		std::string tok;
		while (ss >> tok)
		{
			char* end = nullptr;
			const double d = std::strtod(tok.c_str(), &end);
			if (end == tok.c_str() || *end != '\0')
				throw Error(path + ":" + std::to_string(lineNo) + ": not a number: '" + tok + "'");
			if (!std::isfinite(d))
				throw Error(path + ":" + std::to_string(lineNo) + ": non-finite value '" + tok + "'");
			v.push_back(d);
		}
		if (v.size() != 8)
			throw Error(
				path + ":" + std::to_string(lineNo) + ": expected 8 columns (t tx ty tz qx qy qz qw), found " +
				std::to_string(v.size()));
		TumPose p{v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]};
		if (p.qx * p.qx + p.qy * p.qy + p.qz * p.qz + p.qw * p.qw < 1e-12)
			throw Error(path + ":" + std::to_string(lineNo) + ": zero quaternion");
		poses.push_back(p);
	}
	return poses;
}

void writeTum(const std::string& path, const std::vector<TumPose>& poses, const std::vector<std::string>& comments)
{
	std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "w"), &std::fclose);
	if (!f) throw Error(path + ": cannot write TUM trajectory file");
	for (const auto& c : comments) std::fprintf(f.get(), "# %s\n", c.c_str());
	for (const auto& p : poses)
		std::fprintf(
			f.get(), "%.6f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", p.t, p.x, p.y, p.z, p.qx, p.qy, p.qz, p.qw);
	if (std::ferror(f.get())) throw Error(path + ": write error");
}
}  // namespace spf
