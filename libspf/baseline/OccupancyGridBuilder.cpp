#include "libspf/baseline/OccupancyGridBuilder.h"

#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/img/CImage.h>
#include <mrpt/io/CMemoryStream.h>
#include <opencv2/imgcodecs.hpp>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/serialization/CArchive.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "libspf/core/AtomicFile.h"
#include "libspf/core/Error.h"
#include "libspf/eval/TrajectoryAssociation.h"

namespace spf
{
std::uint64_t scanFingerprint(const mrpt::obs::CObservation2DRangeScan& scan)
{
	std::uint64_t h = 14695981039346656037ULL;
	auto mix = [&h](const void* data, std::size_t n) {
		const auto* b = static_cast<const unsigned char*>(data);
		for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ULL;
	};
	for (std::size_t i = 0; i < scan.getScanSize(); ++i)
	{
		const float r = scan.getScanRange(i);
		const unsigned char v = scan.getScanRangeValidity(i) ? 1 : 0;
		mix(&r, sizeof r);
		mix(&v, 1);
	}
	return h;
}

std::optional<double> shareOfScansInGrid(const std::vector<RawlogFrame>& frames, const GridInfo& info)
{
	if (info.scanFingerprints.empty()) return std::nullopt;
	std::size_t scans = 0, shared = 0;
	for (const auto& f : frames)
		if (f.scan)
		{
			++scans;
			shared += std::binary_search(info.scanFingerprints.begin(), info.scanFingerprints.end(), scanFingerprint(*f.scan));
		}
	if (scans == 0) return std::nullopt;
	return static_cast<double>(shared) / static_cast<double>(scans);
}

mrpt::maps::COccupancyGridMap2D buildOccupancyGrid(
	const std::vector<RawlogFrame>& frames, const std::vector<TumPose>& gt, const GridBuildOptions& opts,
	GridBuildReport* report)
{
	if (gt.empty()) throw Error("grid map: no ground-truth poses");
	if (!(opts.resolution > 0)) throw Error("grid map: resolution must be positive");
	std::vector<double> scanStamps, gtStamps;
	std::vector<std::size_t> scanFrames;
	for (std::size_t i = 0; i < frames.size(); ++i)
		if (frames[i].scan)
		{
			scanStamps.push_back(frames[i].stamp());
			scanFrames.push_back(i);
		}
	for (const auto& p : gt) gtStamps.push_back(p.t);
	std::vector<std::size_t> scanIdx, gtIdx;
	eval::matchTimeIndices(scanStamps, gtStamps, opts.tMaxDiff, 0.0, scanIdx, gtIdx);

	GridBuildReport rep;
	rep.scans = scanStamps.size();
	rep.inserted = scanIdx.size();
	rep.withoutPose = rep.scans - rep.inserted;
	if (report) *report = rep;
	if (scanIdx.empty())
		throw Error(
			"grid map: none of the " + std::to_string(rep.scans) + " scans has a ground-truth pose within " +
			std::to_string(opts.tMaxDiff) + " s");

	double xmin = gt[gtIdx[0]].x, xmax = xmin, ymin = gt[gtIdx[0]].y, ymax = ymin;
	for (auto g : gtIdx)
	{
		xmin = std::min(xmin, gt[g].x);
		xmax = std::max(xmax, gt[g].x);
		ymin = std::min(ymin, gt[g].y);
		ymax = std::max(ymax, gt[g].y);
	}
	mrpt::maps::COccupancyGridMap2D grid(
		static_cast<float>(xmin - opts.margin), static_cast<float>(xmax + opts.margin),
		static_cast<float>(ymin - opts.margin), static_cast<float>(ymax + opts.margin),
		static_cast<float>(opts.resolution));
	grid.insertionOptions.maxDistanceInsertion = opts.maxInsertRange;
	grid.insertionOptions.considerInvalidRangesAsFreeSpace = opts.invalidBeamsClear;
	grid.insertionOptions.maxFreenessUpdateCertainty = opts.freeUpdateCertainty;
	for (std::size_t k = 0; k < scanIdx.size(); ++k)
	{
		const auto& p = gt[gtIdx[k]];
		const mrpt::poses::CPose3D robot(p.x, p.y, 0.0, p.yaw(), 0.0, 0.0);
		const auto& scan = *frames[scanFrames[scanIdx[k]]].scan;
		grid.insertObservation(scan, robot);
		rep.fingerprints.push_back(scanFingerprint(scan));
	}
	if (report) *report = rep;
	return grid;
}

void saveGridDirectory(const std::string& dir, const mrpt::maps::COccupancyGridMap2D& grid, const GridInfo& info)
{
	std::error_code ec;
	std::filesystem::create_directories(dir, ec);
	if (ec) throw Error(dir + ": cannot create grid directory: " + ec.message());
	const std::string bin = dir + "/grid.bin.gz", png = dir + "/grid.png", meta = dir + "/grid.json";
	// Each file whole or not at all; grid.json, which the loader reads for the frame, last.
	{
		mrpt::io::CMemoryStream mem;
		auto arch = mrpt::serialization::archiveFrom(mem);
		arch << grid;
		writeGzipFileAtomically(bin, mem.getRawBufferData(), mem.getTotalBytesCount());
	}
	{
		mrpt::img::CImage image;
		grid.getAsImage(image);	 // as saveAsBitmapFile writes it
		std::vector<uchar> encoded;
		if (!cv::imencode(".png", image.asCvMatRef(), encoded)) throw Error(png + ": cannot encode the image");
		writeFileAtomically(png, std::string(encoded.begin(), encoded.end()));
	}
	nlohmann::json j = {
		{"format", "MRPT COccupancyGridMap2D, serialized, gzip"},
		{"resolution_m", grid.getResolution()},
		{"x_min", grid.getXMin()},
		{"x_max", grid.getXMax()},
		{"y_min", grid.getYMin()},
		{"y_max", grid.getYMax()},
		{"cells_x", grid.getSizeX()},
		{"cells_y", grid.getSizeY()},
		{"png", "grid.png: one pixel per cell, row 0 = y_max (north up)"},
		{"source_rawlog", info.sourceRawlog},
		{"source_poses", info.sourcePoses},
		{"scans_inserted", info.scansInserted}};
	std::vector<std::uint64_t> fp = info.scanFingerprints;
	std::sort(fp.begin(), fp.end());
	nlohmann::json fps = nlohmann::json::array();
	for (auto v : fp) fps.push_back(v);
	j["scan_fingerprints"] = fps;  // scanFingerprint of the inserted scans: which recording mapped
	if (info.origin)
		j["origin"] = {{"lat_deg", info.origin->latDeg()}, {"lon_deg", info.origin->lonDeg()}, {"height_m", info.origin->heightM()}};
	writeFileAtomically(meta, j.dump(2) + "\n");
}

mrpt::maps::COccupancyGridMap2D::Ptr loadGridDirectory(const std::string& dir, GridInfo* info)
{
	const std::string bin = dir + "/grid.bin.gz", meta = dir + "/grid.json";
	if (!std::ifstream(bin).good()) throw Error(bin + ": cannot open occupancy grid (build one with `spf gridmap build`)");
	auto grid = mrpt::maps::COccupancyGridMap2D::Create();
	try
	{
		mrpt::io::CFileGZInputStream in;
		if (!in.open(bin)) throw Error(bin + ": cannot open");
		auto arch = mrpt::serialization::archiveFrom(in);
		arch >> *grid;
	}
	catch (const Error&)
	{
		throw;
	}
	catch (const std::exception& e)
	{
		const std::string msg = e.what();
		throw Error(bin + ": not a readable occupancy grid: " + msg.substr(0, msg.find('\n')));
	}
	if (info)
	{
		*info = GridInfo{};
		std::ifstream m(meta);
		if (m)
		{
			nlohmann::json j;
			try
			{
				m >> j;
				if (j.contains("origin"))
					info->origin = GeoOrigin(
						j["origin"]["lat_deg"].get<double>(), j["origin"]["lon_deg"].get<double>(),
						j["origin"]["height_m"].get<double>());
				info->sourceRawlog = j.value("source_rawlog", "");
				info->sourcePoses = j.value("source_poses", "");
				info->scansInserted = j.value("scans_inserted", std::size_t{0});
				if (j.contains("scan_fingerprints"))
					info->scanFingerprints = j["scan_fingerprints"].get<std::vector<std::uint64_t>>();
				std::sort(info->scanFingerprints.begin(), info->scanFingerprints.end());
			}
			catch (const std::exception& e)
			{
				throw Error(meta + ": malformed grid metadata: " + e.what());
			}
		}
	}
	return grid;
}
}  // namespace spf
