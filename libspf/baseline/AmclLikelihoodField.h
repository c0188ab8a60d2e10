#pragma once
// nav2_amcl's likelihood-field laser model (LikelihoodFieldModel) on an occupancy grid:
//   - the grid is made trinary as map_server does (occupied if p_occ > 0.65, free if
//     p_occ < 0.196, else unknown);
//   - a distance field holds, per cell, the Euclidean distance to the nearest occupied cell,
//     capped at laser_likelihood_max_dist (nav2's map_update_cspace); outside the grid the
//     distance is the cap;
//   - a scan is scored at up to max_beams beams, step = (n - 1) / (max_beams - 1); beams at or
//     beyond the scan's maximum range (and invalid beams, which the importer writes for "no
//     return") are skipped, ranges at or below the minimum count as maximum range;
//   - per used beam pz = z_hit exp(-d^2 / (2 sigma_hit^2)) + z_rand / range_max, and the scan's
//     likelihood is p = 1 + sum pz^3 (nav2's ad-hoc combination), multiplied into the weight.
// Allocation-free per call; the field is built once per grid.

#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/math/TPose2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>

#include <cstdint>
#include <vector>

namespace spf
{
struct LikelihoodFieldParams
{
	double zHit = 0.5, zRand = 0.5, sigmaHit = 0.2;	 //!< nav2: z_hit, z_rand, sigma_hit
	double maxDist = 2.0;  //!< nav2: laser_likelihood_max_dist [m]
	unsigned maxBeams = 60;	 //!< nav2: max_beams
	double laserMinRange = -1, laserMaxRange = -1;	//!< nav2: laser_min/max_range; < 0: the scan's own
};

/** The scan's beams that amcl evaluates, in the sensor frame (precomputed once per scan). */
struct LikelihoodFieldBeams
{
	std::vector<double> range, cosA, sinA;
	double rangeMax = 0;
	mrpt::math::TPose2D sensorPose;	 //!< LiDAR pose on the robot
};

class AmclLikelihoodField
{
   public:
	enum class Cell : std::int8_t
	{
		Free = -1,
		Unknown = 0,
		Occupied = 1
	};

	AmclLikelihoodField(const mrpt::maps::COccupancyGridMap2D& grid, const LikelihoodFieldParams& p);

	/** The beams of `scan` amcl uses (decimation, range limits). `out` is reused. */
	void selectBeams(const mrpt::obs::CObservation2DRangeScan& scan, LikelihoodFieldBeams& out) const;

	/** nav2's p = 1 + sum over the beams of pz^3 for the robot at `pose`. */
	double scanLikelihood(const LikelihoodFieldBeams& beams, const mrpt::math::TPose2D& pose) const;

	/** Distance to the nearest occupied cell at (x, y), capped at maxDist (maxDist off the grid). */
	double distance(double x, double y) const;

	Cell cell(int cx, int cy) const { return m_cells[static_cast<std::size_t>(cx + cy * m_sx)]; }
	const std::vector<std::size_t>& freeCells() const { return m_free; }
	int sizeX() const { return m_sx; }
	int sizeY() const { return m_sy; }
	double cellX(std::size_t idx) const { return m_x0 + (static_cast<double>(idx % m_sx) + 0.5) * m_res; }
	double cellY(std::size_t idx) const { return m_y0 + (static_cast<double>(idx / m_sx) + 0.5) * m_res; }
	const LikelihoodFieldParams& params() const { return m_p; }

   private:
	LikelihoodFieldParams m_p;
	int m_sx = 0, m_sy = 0;
	double m_x0 = 0, m_y0 = 0, m_res = 1;
	std::vector<Cell> m_cells;
	std::vector<float> m_dist;
	std::vector<std::size_t> m_free;
	double m_hitDenom = 1;
};
}  // namespace spf
