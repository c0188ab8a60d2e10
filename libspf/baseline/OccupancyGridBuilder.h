#pragma once
// Occupancy grid of a traverse for the AMCL baseline: the traverse's 2D scans inserted at its
// ground-truth poses (mapping with known poses), saved as a directory that `spf baseline amcl`
// loads: grid.bin.gz (MRPT serialization of COccupancyGridMap2D), grid.png (for viewing) and
// grid.json (resolution, extent, georeference, provenance).

#include <mrpt/maps/COccupancyGridMap2D.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "libspf/geo/GeoOrigin.h"
#include "libspf/io/RawlogFrameReader.h"
#include "libspf/io/TumTrajectory.h"

namespace spf
{
struct GridBuildOptions
{
	double resolution = 0.05;  //!< cell size [m]
	double tMaxDiff = 0.01;	 //!< a scan is used if a GT pose is this close in time [s]
	float maxInsertRange = 15.0f;  //!< returns farther than this are not inserted [m]
	double margin = 5.0;  //!< grid extends this far beyond the GT track [m]
	/** Beams without a return clear the cells along them. Off by default: in a vineyard most
	 * beams have no return, and their rays, passing within a cell of the thin trunks and posts,
	 * would wipe them out of the grid. */
	bool invalidBeamsClear = false;
	/** Certainty of one free-space update (MRPT maxFreenessUpdateCertainty; occupied updates keep
	 * MRPT's 0.65). Below 0.65 so that a trunk hit from a few directions survives the many rays
	 * passing next to it. */
	float freeUpdateCertainty = 0.55f;
};

struct GridBuildReport
{
	std::size_t scans = 0, inserted = 0, withoutPose = 0;
	std::vector<std::uint64_t> fingerprints;  //!< scanFingerprint of every inserted scan
};

/** A hash of a scan's ranges and validity flags (FNV-1a): equal for the same scan imported
 * twice (e.g. with different GPS seeds), different for scans of another recording. Lets a
 * localiser say whether its grid was built from the traverse it localises in. */
std::uint64_t scanFingerprint(const mrpt::obs::CObservation2DRangeScan& scan);

/** Inserts every scan of `frames` whose timestamp has a GT pose within tMaxDiff (planar pose:
 * x, y, yaw of the TUM line; the scan's own sensorPose applies on top). Throws spf::Error if no
 * scan could be placed. */
mrpt::maps::COccupancyGridMap2D buildOccupancyGrid(
	const std::vector<RawlogFrame>& frames, const std::vector<TumPose>& gt, const GridBuildOptions& opts,
	GridBuildReport* report = nullptr);

/** What a grid directory holds besides the grid. */
struct GridInfo
{
	std::optional<GeoOrigin> origin;  //!< the local frame of the grid (if known when built)
	std::string sourceRawlog, sourcePoses;
	std::size_t scansInserted = 0;
	std::vector<std::uint64_t> scanFingerprints;  //!< of the inserted scans (sorted)
};

/** Share of the scans of `frames` whose fingerprint is among the grid's: 1 when the grid was
 * built from this very traverse, ~0 for another recording. nullopt if the grid has none. */
std::optional<double> shareOfScansInGrid(const std::vector<RawlogFrame>& frames, const GridInfo& info);

/** Writes DIR/grid.bin.gz, DIR/grid.png and DIR/grid.json (creating DIR). Throws spf::Error. */
void saveGridDirectory(const std::string& dir, const mrpt::maps::COccupancyGridMap2D& grid, const GridInfo& info);
/** Loads DIR/grid.bin.gz (and DIR/grid.json if present). Throws spf::Error naming the file. */
mrpt::maps::COccupancyGridMap2D::Ptr loadGridDirectory(const std::string& dir, GridInfo* info = nullptr);
}  // namespace spf
