#include "libspf/frontend/PngMaskSource.h"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

#include "libspf/core/PathChecks.h"
#include "libspf/core/Error.h"

namespace spf::frontend
{
namespace fs = std::filesystem;

namespace
{
constexpr int kMaxMaskSide = 16384;	 //!< pixels per side of a mask PNG
constexpr std::size_t kMaxMaskBytes = std::size_t(256) << 20;	 //!< all masks of one frame

std::uint32_t bigEndian32(const unsigned char* p)
{
	return std::uint32_t(p[0]) << 24 | std::uint32_t(p[1]) << 16 | std::uint32_t(p[2]) << 8 | std::uint32_t(p[3]);
}

/** Decodes a mask file, which must be a PNG whose header gives at most kMaxMaskSide pixels
 * per side: checked before the decoder allocates the image (a few bytes can declare
 * gigapixels). */
cv::Mat decodeMaskPng(const std::string& png)
{
	std::ifstream in(png, std::ios::binary);
	if (!in) throw Error(png + ": cannot open");
	const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
	static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
	// Signature, then the IHDR chunk: length, "IHDR", width, height.
	if (bytes.size() < 24 || !std::equal(kSignature, kSignature + 8, bytes.begin()) ||
		std::string(bytes.begin() + 12, bytes.begin() + 16) != "IHDR")
		throw Error(png + ": not a PNG file (no PNG signature and header)");
	const std::uint32_t width = bigEndian32(&bytes[16]), height = bigEndian32(&bytes[20]);
	if (width == 0 || height == 0 || width > std::uint32_t(kMaxMaskSide) || height > std::uint32_t(kMaxMaskSide))
		throw Error(png + ": the PNG header gives " + std::to_string(width) + "x" + std::to_string(height) +
					" pixels; a mask must have 1 to " + std::to_string(kMaxMaskSide) + " per side");
	cv::Mat img;
	try
	{
		img = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
	}
	catch (const cv::Exception& e)
	{
		throw Error(png + ": cannot decode the image (" + e.msg + ")");
	}
	if (img.empty()) throw Error(png + ": cannot decode the image");
	return img;
}
}  // namespace

PngMaskSource::PngMaskSource(std::string directory, PngMaskSourceOptions opts)
	: m_dir(std::move(directory)), m_opts(opts)
{
	if (!isDirectory(m_dir)) throw Error(m_dir + ": mask directory does not exist");
	if (m_opts.indexDigits < 1 || m_opts.indexDigits > 12) throw Error("mask PNG source: indexDigits must be in [1, 12]");
	const std::string shared = m_dir + "/classes.csv";
	if (pathExists(shared)) m_shared = readClassTable(shared);
}

namespace
{
std::vector<std::string> csvCells(const std::string& line)
{
	std::vector<std::string> c;
	std::stringstream ss(line);
	for (std::string cell; std::getline(ss, cell, ',');) c.push_back(cell);
	return c;
}

/** An instance id in [1, 65535] (0 is "no instance" in the PNG). */
int parseInstanceId(const std::string& cell, const std::string& where)
{
	int id = 0;
	try
	{
		std::size_t used = 0;
		id = std::stoi(cell, &used);
		if (used != cell.size()) throw std::invalid_argument(cell);
	}
	catch (const std::exception&)
	{
		throw Error(where + ": bad instance id '" + cell + "'");
	}
	if (id <= 0 || id > 65535) throw Error(where + ": instance id must be in [1, 65535] (0 = no instance)");
	return id;
}

/** The optional third cell, a finite score; 1 when absent or empty. */
float parseScore(const std::vector<std::string>& c, const std::string& where)
{
	if (c.size() < 3 || c[2].empty()) return 1;
	float score = 1;
	try
	{
		score = std::stof(c[2]);
	}
	catch (const std::exception&)
	{
		throw Error(where + ": bad score '" + c[2] + "'");
	}
	if (!std::isfinite(score)) throw Error(where + ": bad score '" + c[2] + "'");
	return score;
}
}  // namespace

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
		const std::vector<std::string> c = csvCells(line);
		if (!header)
		{
			header = true;
			if (c.size() < 2 || c[0] != "id" || c[1] != "class")
				throw Error(path + ":" + std::to_string(lineNo) + ": expected the header \"id,class[,score]\"");
			continue;
		}
		const std::string where = path + ":" + std::to_string(lineNo);
		if (c.size() < 2) throw Error(where + ": expected id,class[,score]");
		const int id = parseInstanceId(c[0], where);
		const auto cls = parseClassName(c[1]);
		if (!cls || *cls == LandmarkClass::Background) throw Error(where + ": unknown class '" + c[1] + "'");
		const float score = parseScore(c, where);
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
	if (!pathExists(png))
	{
		if (m_missing.frames++ == 0) m_missing.first = png;
		return set;
	}
	const cv::Mat img = decodeMaskPng(png);
	if (img.channels() != 1 || (img.depth() != CV_16U && img.depth() != CV_8U))
		throw Error(png + ": an instance-id mask must be a single-channel 8- or 16-bit image");
	cv::Mat1w ids;
	img.convertTo(ids, CV_16U);
	const std::string csv = m_dir + "/" + key + ".csv";
	const ClassTable table = pathExists(csv) ? readClassTable(csv) : m_shared ? *m_shared : ClassTable{};
	if (!pathExists(csv) && !m_shared) throw Error(png + ": no class table (" + csv + " or classes.csv)");
	std::map<int, std::pair<cv::Mat1b, cv::Rect>> masks;  // id -> mask, bounds
	for (int r = 0; r < ids.rows; ++r)
		for (int c = 0; c < ids.cols; ++c)
		{
			const int id = ids(r, c);
			if (id == 0) continue;
			auto it = masks.find(id);
			if (it == masks.end())
			{
				// Refused before a mask of the image's size is allocated for it.
				if (table.find(id) == table.end())
					throw Error(png + ": instance id " + std::to_string(id) + " has no entry in the class table");
				const std::size_t pixels = std::size_t(ids.rows) * std::size_t(ids.cols);
				if ((masks.size() + 1) * pixels > kMaxMaskBytes)
					throw Error(png + ": more than " + std::to_string(masks.size()) + " instances of " +
								std::to_string(ids.cols) + "x" + std::to_string(ids.rows) +
								" pixels (one full-size mask each would exceed 256 MiB)");
				it = masks.emplace(id, std::make_pair(cv::Mat1b(ids.rows, ids.cols, uchar(0)), cv::Rect(c, r, 1, 1))).first;
			}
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
