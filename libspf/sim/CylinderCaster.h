#pragma once
// Exact 2D ray casting against circles (the footprints of vertical cylinders) with a uniform
// grid index: the cost of a ray depends on the cells it crosses, not on the size of the world.

#include <cstdint>
#include <vector>

namespace spf::sim
{
struct Circle
{
	double x = 0, y = 0, r = 0;
	int id = 0;	 //!< caller's identifier, returned with hits
};

struct CircleHit
{
	bool hit = false;
	double range = 0;  //!< distance from the ray origin to the entry point [m]
	int id = -1;
};

class CylinderCaster
{
   public:
	CylinderCaster() = default;
	explicit CylinderCaster(std::vector<Circle> circles, double cellSize = 1.0);

	/** First circle entered by the ray from (ox, oy) along the unit vector (dx, dy) within
	 * maxRange. Circles containing the origin are ignored (a sensor inside a thin scatterer
	 * sees out of it). Ties are broken by the lower circle index, as in castBruteForce. */
	CircleHit cast(double ox, double oy, double dx, double dy, double maxRange) const;
	/** Every circle entered within maxRange, nearest first (ties: lower index first). */
	void castAll(
		double ox, double oy, double dx, double dy, double maxRange, std::vector<CircleHit>& out) const;
	/** Reference: tests every circle. */
	CircleHit castBruteForce(double ox, double oy, double dx, double dy, double maxRange) const;

	const std::vector<Circle>& circles() const { return m_circles; }

   private:
	/** Visits the cells crossed by the ray in order; `visit(cellIndex, tExit)` returns false
	 * to stop. */
	template <class Visit>
	void traverse(double ox, double oy, double dx, double dy, double maxRange, Visit&& visit) const;

	std::vector<Circle> m_circles;
	double m_cell = 1.0;
	double m_x0 = 0, m_y0 = 0;
	int m_nx = 0, m_ny = 0;
	std::vector<std::uint32_t> m_cellStart;	 //!< CSR layout: circles of cell c in [start[c], start[c+1])
	std::vector<std::uint32_t> m_cellItems;
};

/** Entry distance of the ray into the circle, or a negative value for no entry (missed,
 * behind, or origin inside). */
double rayCircleEntry(double ox, double oy, double dx, double dy, const Circle& c);
}  // namespace spf::sim
