#include "libspf/io/InstanceMaskFile.h"

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "libspf/core/PathChecks.h"
#include "libspf/core/Error.h"
#include "libspf/core/Types.h"
#include "libspf/io/CsvText.h"

namespace spf
{
namespace fs = std::filesystem;

namespace
{
// Class code of an id encoded as 1000 * class + k (the simulator's dataset export).
constexpr int kClassCodeBase = 1000;

std::string canonicalClass(const std::string& name)
{
	const auto c = parseClassName(name);
	return c ? std::string(className(*c)) : name;
}

// "instance,class" / "id,class[,score]" lines; a first line naming the columns is a header.
std::map<int, std::string> readClassTable(const std::string& path)
{
	std::map<int, std::string> table;
	std::ifstream in(path);
	std::string line;
	std::vector<std::string> fields;
	for (std::size_t lineNo = 1; std::getline(in, line); ++lineNo)
	{
		csv::stripCr(line);
		if (csv::trim(line).empty() || line[0] == '#') continue;
		csv::split(line, fields);
		const std::string where = path + ":" + std::to_string(lineNo);
		if (fields.size() != 2 && fields.size() != 3) throw Error(where + ": expected 'instance,class[,score]'");
		const std::string first = csv::trim(fields[0]);
		if (table.empty() && (first == "instance" || first == "id")) continue;
		const double id = csv::parseDouble(fields[0], where + ": instance id");
		const std::string cls = csv::trim(fields[1]);
		if (id < 1 || id > 65535 || id != std::floor(id) || cls.empty() || cls.find('/') != std::string::npos)
			throw Error(where + ": need an instance id in 1..65535 and a class name without '/'");
		table[int(id)] = canonicalClass(cls);
	}
	if (in.bad()) throw Error(path + ": read error");
	return table;
}
}  // namespace

InstanceMask readInstanceMaskFile(const std::string& png)
{
	cv::Mat raw;
	try
	{
		raw = cv::imread(png, cv::IMREAD_UNCHANGED);
	}
	catch (const cv::Exception& e)
	{
		throw Error(png + ": cannot decode instance mask: " + e.what());
	}
	if (raw.empty()) throw Error(png + ": cannot decode instance mask");
	if (raw.channels() != 1 || (raw.depth() != CV_8U && raw.depth() != CV_16U))
		throw Error(png + ": instance mask must be a single-channel 8- or 16-bit PNG");

	InstanceMask m;
	raw.convertTo(m.ids, CV_16U);
	std::set<int> present;
	for (int r = 0; r < m.ids.rows; ++r)
	{
		const auto* row = m.ids.ptr<uint16_t>(r);
		for (int c = 0; c < m.ids.cols; ++c)
			if (row[c]) present.insert(row[c]);
	}

	std::map<int, std::string> table;
	bool haveTable = false;
	for (const auto& candidate :
		 {fs::path(png).replace_extension(".csv"), fs::path(png).parent_path() / "classes.csv"})
		if (pathExists(candidate))
		{
			table = readClassTable(candidate.string());
			haveTable = true;
			break;
		}
	for (int id : present)
	{
		std::string cls = "instance";
		if (haveTable)
		{
			if (auto it = table.find(id); it != table.end()) cls = it->second;
		}
		else if (id >= kClassCodeBase)
		{
			const int code = id / kClassCodeBase;
			if (code == int(LandmarkClass::Trunk) || code == int(LandmarkClass::Pole))
				cls = std::string(className(static_cast<LandmarkClass>(code)));
		}
		m.classOf[id] = cls;
	}
	return m;
}
}  // namespace spf
