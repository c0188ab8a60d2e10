#pragma once
// Reads an MRPT rawlog frame by frame: consecutive observations with the same timestamp form a
// frame (the importer and the simulator write every observation of a frame with the frame's
// timestamp). Both rawlog layouts are accepted: a plain stream of observations, and
// action / sensory-frame pairs (actions are skipped; the odometry comes from
// CObservationOdometry). Observations are picked up by type: the first 2D scan, odometry, GPS
// and RGB-D observation of a frame; anything else is kept in `others`.
//
// Integrity: the file is read through CCheckedInputStream (corrupt gzip data and length fields
// larger than the file are errors naming the byte offset). A file that ends inside an object
// is a truncation: an error in strict mode, otherwise reading stops there and warnings() says
// where. Odometry and GPS observations with non-finite or impossible values (and, given the
// map's extent, GPS fixes far from it) are dropped from their frame, one by one, and counted
// (rejected()).

#include <mrpt/core/Clock.h>
#include <mrpt/obs/CObservation.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservation3DRangeScan.h>
#include <mrpt/obs/CObservationGPS.h>
#include <mrpt/obs/CObservationOdometry.h>

#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "libspf/core/CCheckedInputStream.h"
#include "libspf/geo/GeoOrigin.h"

namespace spf
{
struct RawlogFrame
{
	/** The frame's position in its rawlog, from 0: what names the frame's own files (e.g. the
	 * camera front end's mask PNGs), whatever order the frames are processed in. */
	std::size_t index = 0;
	mrpt::Clock::time_point timestamp{};
	mrpt::obs::CObservation2DRangeScan::Ptr scan;
	mrpt::obs::CObservationOdometry::Ptr odometry;
	mrpt::obs::CObservationGPS::Ptr gps;
	mrpt::obs::CObservation3DRangeScan::Ptr camera;  //!< RGB-D frame, with instance masks if any
	std::vector<mrpt::obs::CObservation::Ptr> others;

	/** TUM timestamp of the frame [s]. */
	double stamp() const { return mrpt::Clock::toDouble(timestamp); }
};

class RawlogFrameReader
{
   public:
	/** Opens the rawlog (gz or plain). Throws spf::Error if it cannot be opened. */
	explicit RawlogFrameReader(const std::string& path, bool strict = false);

	/** Reads the next frame; false at the end of the file. Throws spf::Error naming the file
	 * and the entry for a corrupt or truncated file or an observation without a timestamp. */
	bool next(RawlogFrame& frame);

	/** Where the robot can be: the bounding box [m] of a map in its local ENU frame. A GPS fix
	 * farther than kMaxGpsOffMapM from it is rejected like a non-finite one (rejected()). */
	struct GpsRegion
	{
		GeoOrigin origin;
		double xmin = 0, xmax = 0, ymin = 0, ymax = 0;
	};
	/** A fix this far from the map's bounding box is not the robot on the map: the largest
	 * errors of fixes a receiver reports as valid (multipath, a datum mix-up such as OSGB36
	 * taken for WGS84, about 120 m) are a few hundred metres; 1 km is beyond them and far
	 * less than the distance to another site (a rawlog recorded elsewhere, or the wrong map). */
	static constexpr double kMaxGpsOffMapM = 1000;
	void setGpsRegion(const GpsRegion& region) { m_gpsRegion = region; }

	const std::string& path() const { return m_path; }
	std::size_t entriesRead() const { return m_entry; }
	std::size_t framesRead() const { return m_frames; }

	struct Rejected
	{
		std::size_t odometry = 0, gps = 0;
		std::string first;	//!< file, entry and reason of the first one
	};
	const Rejected& rejected() const { return m_rejected; }
	/** Set when the file ended inside an object (non-strict mode): where, after how many frames. */
	const std::optional<std::string>& truncation() const { return m_truncation; }
	/** Truncation and rejected observations, one line each (empty if none). */
	std::vector<std::string> warnings() const;

   private:
	bool readObservation(mrpt::obs::CObservation::Ptr& obs);
	void reject(std::size_t& count, const std::string& problem);
	std::string gpsProblem(const mrpt::obs::CObservationGPS& g) const;

	std::string m_path;
	bool m_strict = false;
	std::unique_ptr<CCheckedInputStream> m_in;
	//!< from a sensory frame, or read ahead; with the index of the entry that held it
	std::deque<std::pair<mrpt::obs::CObservation::Ptr, std::size_t>> m_pending;
	std::size_t m_entry = 0, m_frames = 0, m_obsEntry = 0;
	bool m_eof = false;
	std::string m_truncatedAt;	//!< where the file ended inside an object
	std::optional<std::string> m_truncation;
	Rejected m_rejected;
	std::optional<GpsRegion> m_gpsRegion;
};

/** Reads a whole rawlog into frames (convenience for tools that need random access); the
 * reader's warnings go to stderr. */
std::vector<RawlogFrame> readRawlogFrames(const std::string& path, bool strict = false);
}  // namespace spf
