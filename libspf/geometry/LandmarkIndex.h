#pragma once
// Nearest surveyed landmark to a point, through a uniform grid: the lookup of the point-landmark
// term of the likelihood. Exact within the query radius; const and thread-safe.

#include <cstdint>
#include <optional>
#include <vector>

#include "libspf/core/Types.h"

namespace spf
{
class LandmarkIndex
{
   public:
	LandmarkIndex() = default;
	/** `cellSize` [m] should be about the largest query radius. */
	explicit LandmarkIndex(const std::vector<Landmark>& landmarks, double cellSize = 1.0);

	/** Squared distance to the nearest landmark within `radius` of (x, y), or radius^2 if none;
	 * with `cls`, only landmarks of that class count. */
	double nearestSquaredDistance(
		double x, double y, double radius, std::optional<LandmarkClass> cls = std::nullopt) const;

	/** Reference for tests: the same by checking every landmark. */
	static double nearestSquaredDistanceBruteForce(const std::vector<Landmark>& landmarks, double x, double y,
		double radius, std::optional<LandmarkClass> cls = std::nullopt);

	bool empty() const { return m_x.empty(); }

   private:
	double m_cell = 1.0, m_x0 = 0, m_y0 = 0;
	long m_nx = 0, m_ny = 0;
	std::vector<std::uint32_t> m_cellStart;	 //!< CSR: the points of cell c are [m_cellStart[c], m_cellStart[c+1])
	std::vector<double> m_x, m_y;  //!< the landmarks, grouped by cell
	std::vector<LandmarkClass> m_cls;
};
}  // namespace spf
