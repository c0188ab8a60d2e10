#pragma once
// Exact first intersection of a 2D ray with the semantic walls, through a uniform grid so
// that the cost of a cast depends on the ray's length, not on the size of the vineyard.
//
// The index is immutable after construction: the casts are const and can be called from any
// number of threads at once (cast/castDirection allocate nothing; castFan uses the caller's
// per-thread scratch).

#include <cstdint>
#include <vector>

#include "libspf/core/Types.h"
#include "libspf/geometry/RaySegment.h"

namespace spf
{
/** Result of a ray cast. On a miss: hit=false, range=maxRange, cls=Background, wall=-1. */
struct RayHit
{
	bool hit = false;
	double range = 0;  //!< [m] distance from the ray origin to the first contact
	LandmarkClass cls = LandmarkClass::Background;	//!< class of the wall hit
	int wall = -1;	//!< index of the wall hit in the vector the index was built from
};

class WallIndex
{
   public:
	static constexpr double kDefaultCellSize = 1.0;	 //!< [m]
	/** Above this many cells the cell size is enlarged (maps spanning many kilometres). */
	static constexpr std::size_t kMaxCells = std::size_t(1) << 24;

	WallIndex() = default;	//!< an index of no walls: every cast misses
	explicit WallIndex(const std::vector<Wall>& walls, double cellSize = kDefaultCellSize);

	/** First wall hit by the ray from (ox, oy) at `angle` [rad, CCW from +x], within
	 * maxRange [m]. Ties in range go to the lowest wall index. */
	RayHit cast(double ox, double oy, double angle, double maxRange) const;
	/** Same, with the direction given as a unit vector (dx, dy): callers that already have
	 * the direction's cosine and sine save the trigonometry. */
	RayHit castDirection(double ox, double oy, double dx, double dy, double maxRange) const;

	/** Working memory of castFan, one per thread: kept between calls so that casting a
	 * scan allocates nothing once it has grown. Any index may use any scratch. */
	struct FanScratch
	{
		struct Candidate
		{
			double dmin;  //!< lower bound of any range the kernel can return for the wall
			double lo, width;  //!< directions that can reach it (pseudo-angle, padded)
			std::uint32_t wall;
			bool everyDirection;  //!< (too close to the origin for a direction interval)
		};
		std::vector<std::uint32_t> stamp;  //!< per wall: generation it was last gathered in
		std::uint32_t generation = 0;
		std::vector<Candidate> candidates;
		std::vector<std::uint64_t> order;  //!< candidates by ascending dmin (castFan's sort key)
		std::vector<std::uint32_t> binStart, binFill;
		std::vector<std::uint32_t> binWall;	 //!< per direction bin, ascending dmin
		std::vector<double> binDmin;
	};

	/** The n rays from one origin (ox, oy) in the unit directions (dx[i], dy[i]), within
	 * maxRange, as one batch (the beams of a scan): out[i] is exactly
	 * castDirection(ox, oy, dx[i], dy[i], maxRange). The walls within maxRange of the origin
	 * are gathered once and sorted into direction bins, so a ray only tests the walls
	 * that lie in its direction, nearest first. */
	void castFan(double ox, double oy, const double* dx, const double* dy, std::size_t n,
				 double maxRange, RayHit* out, FanScratch& scratch) const;

	std::size_t wallCount() const { return m_wallClass.size(); }
	double cellSize() const { return m_cell; }
	int cellsX() const { return m_nx; }
	int cellsY() const { return m_ny; }
	/** Total (wall, cell) registrations: a wall crossing three cells counts three times. */
	std::size_t entryCount() const { return m_entries.size(); }

   private:
	/** Cell size (doubled from cellSize until the grid fits) and the grid box around the walls. */
	void chooseGrid(double minX, double minY, double width, double height, double cellSize);
	/** Each wall's id in every cell within the margin of it (counting pass, then fill). */
	void registerWalls(const std::vector<Wall>& walls);

	/** The result of a cast: the nearest wall found (`wall` < 0: none) at range `t`. */
	RayHit hitOf(int wall, double t, double maxRange) const;

	double m_minX = 0, m_minY = 0, m_maxX = 0, m_maxY = 0;	//!< grid box [m]
	double m_cell = kDefaultCellSize, m_invCell = 1.0 / kDefaultCellSize;
	double m_margin = 0;	//!< [m] every wall is registered in the cells within this of it
	double m_maxLen = 0;	//!< [m] longest wall
	int m_nx = 0, m_ny = 0;
	std::vector<std::uint32_t> m_cellStart;	 //!< entries of cell c: [m_cellStart[c], m_cellStart[c+1])
	/** Wall indices grouped by cell, row-major (iy * m_nx + ix), ascending in each cell.
	 * Compact (4 bytes an entry) so that the index of a large vineyard stays in cache; the
	 * walls' geometry is stored once, in m_segments. */
	std::vector<std::uint32_t> m_entries;
	std::vector<raykernel::Segment> m_segments;	 //!< per wall, precomputed for the kernel
	std::vector<LandmarkClass> m_wallClass;	 //!< per wall
};

/** Reference implementation: the same intersection kernel against every wall. */
RayHit castRayBruteForce(
	const std::vector<Wall>& walls, double ox, double oy, double angle, double maxRange);

}  // namespace spf
