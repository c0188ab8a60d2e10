#pragma once
// The row/corridor structure of a vineyard map, for evaluation: a straight line fitted to each
// row's landmarks, rows ordered across the vineyard, corridors between adjacent rows (plus the
// two outer corridors beyond the first and the last row), and the headlands beyond the row ends.

#include <Eigen/Core>
#include <vector>

#include "libspf/geometry/MapGeometry.h"

namespace spf
{
struct RowLine
{
	int row = 0;  //!< Landmark::row of the map
	Eigen::Vector2d centre = Eigen::Vector2d::Zero();	//!< centroid of the row's landmarks
	Eigen::Vector2d dir = Eigen::Vector2d::UnitX();	//!< unit direction, all rows pointing the same way (the row axis)
	Eigen::Vector2d normal = Eigen::Vector2d::UnitY();	//!< dir rotated +90 deg: towards the next row in the sorted order
	double alongMin = 0, alongMax = 0;	//!< extent of the landmarks along dir, from the centre
};

class VineyardLayout
{
   public:
	/** Fits the rows of the map (principal axis of its landmarks). Throws spf::Error if a row has
	 * fewer than 2 distinct landmarks or the map has fewer than 2 rows. */
	explicit VineyardLayout(const MapGeometry& map);

	/** Rows sorted across the vineyard (increasing offset along the mean row normal). */
	const std::vector<RowLine>& rows() const { return m_rows; }
	std::size_t corridorCount() const { return m_rows.size() + 1; }

	/** Signed distance from row k's line (k in sorted order), positive towards row k+1. */
	double signedOffset(std::size_t k, const Eigen::Vector2d& p) const;
	/** Index (sorted order) of the row whose line is nearest to p. */
	std::size_t nearestRow(const Eigen::Vector2d& p) const;
	/** Corridor of p: 0 beyond the first row, k between rows k-1 and k, rows().size() beyond the
	 * last. A point exactly on a row's line belongs to the corridor after it. */
	std::size_t corridor(const Eigen::Vector2d& p) const;
	/** Signed distance of p from the centre line of corridor c (the mid-line between its two
	 * rows; for an outer corridor, the line half the local row spacing beyond the outer row). */
	double centreLineOffset(std::size_t c, const Eigen::Vector2d& p) const;
	/** True if p lies beyond the ends, along the row axis, of every row bounding corridor c
	 * (by more than `margin`). */
	bool beyondRowEnds(std::size_t c, const Eigen::Vector2d& p, double margin = 0) const;

   private:
	std::vector<RowLine> m_rows;
};
}  // namespace spf
