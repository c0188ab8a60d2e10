#pragma once
// Resolves the class of detected landmarks by the map: with a prior of the robot's pose (e.g.
// the filter's predicted estimate), each detection takes the class of the nearest surveyed
// landmark within a gate. Detections with no map landmark in the gate can be dropped, which
// also removes the detector's false positives (weeds, stakes, unmapped objects).

#include <mrpt/poses/CPose2D.h>

#include <unordered_map>
#include <vector>

#include "libspf/frontend/FrontendTypes.h"

namespace spf::frontend
{
struct MapClassifierOptions
{
	double gate = 0.5;	//!< [m] largest detection-to-map-landmark distance accepted
	bool overrideDetectorClass = false;	 //!< also relabel detections that already have a class
	bool dropUnmatched = false;	 //!< remove detections with no map landmark within the gate
};

class MapLandmarkClassifier
{
   public:
	/** `mapLandmarks` in the map frame. */
	MapLandmarkClassifier(const std::vector<Landmark>& mapLandmarks, MapClassifierOptions opts = {});

	/** `detections` in the robot frame; `robotPose` in the map frame. Returns how many were
	 * classified from the map. */
	int classify(std::vector<BevLandmark>& detections, const mrpt::poses::CPose2D& robotPose) const;

	/** Nearest map landmark within the gate of a map-frame point, or nullptr. */
	const Landmark* nearest(double x, double y) const;

   private:
	std::vector<Landmark> m_lms;
	MapClassifierOptions m_opts;
	double m_cell;
	std::unordered_map<long long, std::vector<std::size_t>> m_grid;	 // cell key -> landmark indices
	/** ix in the high 32 bits, iy in the low ones (shifted as unsigned: a negative ix is not
	 * undefined behaviour). */
	long long key(long ix, long iy) const
	{
		return static_cast<long long>(
			(static_cast<unsigned long long>(ix) << 32) ^ (static_cast<unsigned long long>(iy) & 0xffffffffULL));
	}
};

}  // namespace spf::frontend
