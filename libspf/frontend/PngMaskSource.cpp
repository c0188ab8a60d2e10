#include "libspf/frontend/PngMaskSource.h"

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "libspf/core/Error.h"

namespace spf::frontend
{
namespace fs = std::filesystem;

PngMaskSource::PngMaskSource(std::string directory, PngMaskSourceOptions opts)
	: m_dir(std::move(directory)), m_opts(opts)
{
	if (!fs::is_directory(m_dir)) throw Error(m_dir + ": mask directory does not exist");
	if (m_opts.indexDigits < 1 || m_opts.indexDigits > 12) throw Error("mask PNG source: indexDigits must be in [1, 12]");
	const std::string shared = m_dir + "/classes.csv";
	if (fs::exists(shared)) m_shared = readClassTable(shared);
}

PngMaskSource::ClassTable PngMaskSource::readClassTable(const std::string& path)
{
	std::ifstream in(path);
	if (!in) throw Error(path + ": cannot open");
	ClassTable t;
	std::string line;
	int lineNo = 0;
	bool header = false;
	while (std::getline(in, line))
	{
		++lineNo;
		if (!line.empty() && line.back() == '\r') line.pop_back();
		if (line.empty() || line[0] == '#') continue;
		std::vector<std::string> c;
		std::stringstream ss(line);
		for (std::string cell; std::getline(ss, cell, ',');) c.push_back(cell);
		if (!header)
		{
			header = true;
			if (c.size() < 2 || c[0] != "id" || c[1] != "class")
				throw Error(path + ":" + std::to_string(lineNo) + ": expected the header \"id,class[,score]\"");
			continue;
		}
		const std::string where = path + ":" + std::to_string(lineNo);
		if (c.size() < 2) throw Error(where + ": expected id,class[,score]");
		int id = 0;
		try
		{
			std::size_t used = 0;
			id = std::stoi(c[0], &used);
			if (used != c[0].size()) throw std::invalid_argument(c[0]);
		}
		catch (const std::exception&)
		{
			throw Error(where + ": bad instance id '" + c[0] + "'");
		}
		if (id <= 0 || id > 65535) throw Error(where + ": instance id must be in [1, 65535] (0 = no instance)");
		const auto cls = parseClassName(c[1]);
		if (!cls || *cls == LandmarkClass::Background) throw Error(where + ": unknown class '" + c[1] + "'");
		float score = 1;
		if (c.size() >= 3 && !c[2].empty())
		{
			try
			{
				score = std::stof(c[2]);
			}
			catch (const std::exception&)
			{
				throw Error(where + ": bad score '" + c[2] + "'");
			}
			if (!std::isfinite(score)) throw Error(where + ": bad score '" + c[2] + "'");
		}
		if (!t.emplace(id, Entry{*cls, score}).second) throw Error(where + ": instance id " + c[0] + " listed twice");
	}
	if (!header) throw Error(path + ": empty class table");
	return t;
}

InstanceMaskSet PngMaskSource::masksFor(const MaskRequest& req)
{
	std::string key = req.frameKey;
	if (key.empty())
	{
		if (req.frameIndex < 0) throw Error("mask PNG source: the request has neither a frame key nor an index");
		key = std::to_string(req.frameIndex);
		if (int(key.size()) < m_opts.indexDigits) key.insert(0, std::size_t(m_opts.indexDigits) - key.size(), '0');
	}
	InstanceMaskSet set;
	set.space = m_opts.space;
	const std::string png = m_dir + "/" + key + ".png";
	if (!fs::exists(png))
	{
		++m_missing;
		return set;
	}
	const cv::Mat img = cv::imread(png, cv::IMREAD_UNCHANGED);
	if (img.empty()) throw Error(png + ": cannot decode the image");
	if (img.channels() != 1 || (img.depth() != CV_16U && img.depth() != CV_8U))
		throw Error(png + ": an instance-id mask must be a single-channel 8- or 16-bit image");
	cv::Mat1w ids;
	img.convertTo(ids, CV_16U);
	const std::string csv = m_dir + "/" + key + ".csv";
	const ClassTable table = fs::exists(csv) ? readClassTable(csv) : m_shared ? *m_shared : ClassTable{};
	if (!fs::exists(csv) && !m_shared) throw Error(png + ": no class table (" + csv + " or classes.csv)");
	std::map<int, std::pair<cv::Mat1b, cv::Rect>> masks;  // id -> mask, bounds
	for (int r = 0; r < ids.rows; ++r)
		for (int c = 0; c < ids.cols; ++c)
		{
			const int id = ids(r, c);
			if (id == 0) continue;
			auto it = masks.find(id);
			if (it == masks.end())
				it = masks.emplace(id, std::make_pair(cv::Mat1b(ids.rows, ids.cols, uchar(0)), cv::Rect(c, r, 1, 1))).first;
			it->second.first(r, c) = 255;
			it->second.second |= cv::Rect(c, r, 1, 1);
		}
	for (auto& [id, mb] : masks)
	{
		const auto e = table.find(id);
		if (e == table.end())
			throw Error(png + ": instance id " + std::to_string(id) + " has no entry in the class table");
		set.masks.push_back({std::move(mb.first), e->second.cls, e->second.score, id, mb.second});
	}
	return set;
}
}  // namespace spf::frontend
