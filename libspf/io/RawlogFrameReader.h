#pragma once
// Reads an MRPT rawlog frame by frame: consecutive observations with the same timestamp form a
// frame (the importer and the simulator write every observation of a frame with the frame's
// timestamp). Both rawlog layouts are accepted: a plain stream of observations, and
// action / sensory-frame pairs (actions are skipped; the odometry comes from
// CObservationOdometry). Observations are picked up by type: the first 2D scan, odometry, GPS
// and RGB-D observation of a frame; anything else is kept in `others`.

#include <mrpt/core/Clock.h>
#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/obs/CObservation.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservation3DRangeScan.h>
#include <mrpt/obs/CObservationGPS.h>
#include <mrpt/obs/CObservationOdometry.h>

#include <deque>
#include <memory>
#include <string>
#include <vector>

namespace spf
{
struct RawlogFrame
{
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
	explicit RawlogFrameReader(const std::string& path);

	/** Reads the next frame; false at the end of the file. Throws spf::Error naming the file
	 * and the entry for a corrupt or truncated file or an observation without a timestamp. */
	bool next(RawlogFrame& frame);

	const std::string& path() const { return m_path; }
	std::size_t entriesRead() const { return m_entry; }

   private:
	bool readObservation(mrpt::obs::CObservation::Ptr& obs);

	std::string m_path;
	std::unique_ptr<mrpt::io::CFileGZInputStream> m_in;
	std::deque<mrpt::obs::CObservation::Ptr> m_pending;	 //!< from a sensory frame, or read ahead
	std::size_t m_entry = 0;
	bool m_eof = false;
};

/** Reads a whole rawlog into frames (convenience for tools that need random access). */
std::vector<RawlogFrame> readRawlogFrames(const std::string& path);
}  // namespace spf
