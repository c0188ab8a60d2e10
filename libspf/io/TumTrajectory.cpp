#include "libspf/io/TumTrajectory.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include "libspf/core/Error.h"
#include "libspf/core/AtomicFile.h"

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
			if (tok.find_first_of("xX") != std::string::npos)
				throw Error(path + ":" + std::to_string(lineNo) + ": not a decimal number: '" + tok + "'");
			v.push_back(d);
		}
		if (v.size() != 8)
			throw Error(
				path + ":" + std::to_string(lineNo) + ": expected 8 columns (t tx ty tz qx qy qz qw), found " +
				std::to_string(v.size()));
		TumPose p{v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]};
		// Map-frame metres: beyond 10 000 km is no position on Earth (and squares overflow).
		for (double c : {p.x, p.y, p.z})
			if (std::abs(c) > 1e7)
				throw Error(path + ":" + std::to_string(lineNo) + ": position " + std::to_string(c) +
							" m out of range [-1e7, 1e7]");
		if (!poses.empty() && p.t < poses.back().t)
			throw Error(path + ":" + std::to_string(lineNo) + ": timestamp " + std::to_string(p.t) +
						" is earlier than the previous pose's (" + std::to_string(poses.back().t) +
						"): the poses must be in time order");
		if (p.qx * p.qx + p.qy * p.qy + p.qz * p.qz + p.qw * p.qw < 1e-12)
			throw Error(path + ":" + std::to_string(lineNo) + ": zero quaternion");
		poses.push_back(p);
	}
	return poses;
}

void writeTum(const std::string& path, const std::vector<TumPose>& poses, const std::vector<std::string>& comments)
{
	AtomicFile f(path);
	for (const auto& c : comments) f.stream() << "# " << c << "\n";
	char line[256];
	for (const auto& p : poses)
	{
		std::snprintf(
			line, sizeof line, "%.6f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", p.t, p.x, p.y, p.z, p.qx, p.qy, p.qz, p.qw);
		f.stream() << line;
	}
	f.commit();
}
}  // namespace spf
