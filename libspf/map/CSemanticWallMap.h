#pragma once
// The semantic wall map as an MRPT metric map: the filter (ours or the stock
// pf-localization app) asks it for the likelihood of each CObservationSemanticScan.
// File format and ini keys: docs/map-format.md; the likelihood: docs/likelihood.md.

#include <mrpt/maps/CMetricMap.h>
#include <mrpt/poses/CPose2D.h>

#include <string>

#include "libspf/likelihood/SemanticLikelihood.h"
#include "libspf/geometry/MapGeometry.h"
#include "libspf/geometry/LandmarkIndex.h"
#include "libspf/geometry/WallIndex.h"

namespace spf
{
class CSemanticWallMap : public mrpt::maps::CMetricMap
{
	DEFINE_SERIALIZABLE(CSemanticWallMap, spf)

   public:
	CSemanticWallMap() = default;
	explicit CSemanticWallMap(MapGeometry geometry);

	/** Replaces the map's content and rebuilds the ray-casting index. */
	void setGeometry(MapGeometry geometry);
	const MapGeometry& geometry() const { return m_geometry; }
	const WallIndex& index() const { return m_index; }

	/** Used by computeObservationLikelihood(). Not part of the map file (MRPT's convention:
	 * the file holds geometry, the options come from the configuration): `spf localize` sets
	 * them from its config's `likelihood` section, an ini map definition from its
	 * `_likelihoodOpts` section; the defaults until then (docs/likelihood.md). */
	TSemanticLikelihoodOptions likelihoodOptions;

	/** The likelihood of a semantic scan at a robot pose, with its breakdown. */
	double evaluate(
		const CObservationSemanticScan& obs, const mrpt::poses::CPose2D& robotPose,
		LikelihoodBreakdown* breakdown = nullptr) const;
	/** evaluate() at `count` poses: robotPose moved by each of `translations` (map frame), its
	 * heading kept, into out[0..count); the same values, the rays' directions computed once. */
	void evaluateTranslated(const CObservationSemanticScan& obs, const mrpt::poses::CPose2D& robotPose,
		const mrpt::math::TPoint2D* translations, std::size_t count, double* out) const;

	/** Writes the map (geometry and origin) as a gz-compressed MRPT serialization. Throws
	 * spf::Error naming the file. */
	void saveToFile(const std::string& path) const;
	/** Reads a file written by saveToFile(), of any version; the likelihood options older
	 * versions stored are ignored. Throws spf::Error naming the file. */
	static Ptr loadFromFile(const std::string& path);

	// CMetricMap
	bool isEmpty() const override;
	/** Writes PREFIX_walls.csv and PREFIX_landmarks.csv (local ENU metres). */
	void saveMetricMapRepresentationToFile(const std::string& prefix) const override;
	/** Walls as coloured line segments per class (poles red, trunks brown), landmarks as
	 * points. */
	void getVisualizationInto(mrpt::opengl::CSetOfObjects& o) const override;
	std::string asString() const override;

	MAP_DEFINITION_START(CSemanticWallMap)
	/** [..._creationOpts] map_file: a map written by saveToFile / `spf map build`. */
	std::string map_file;
	/** [..._creationOpts] survey_file (+ optional survey_config YAML): build from a survey. */
	std::string survey_file, survey_config;
	/** Directory of the ini file, for relative paths (empty: the working directory). */
	std::string baseDirectory;
	/** [..._likelihoodOpts] */
	TSemanticLikelihoodOptions likelihoodOpts;
	MAP_DEFINITION_END(CSemanticWallMap)

   private:
	MapGeometry m_geometry;
	WallIndex m_index;
	LandmarkIndex m_landmarkIndex;  //!< for the point-landmark term

	void internal_clear() override;
	/** The map is static: observations are never inserted. */
	bool internal_insertObservation(
		const mrpt::obs::CObservation& obs,
		const std::optional<const mrpt::poses::CPose3D>& robotPose) override;
	/** semanticLogLikelihood for a CObservationSemanticScan, 0 for any other observation
	 * (CMultiMetricMap adds every sub-map's value for every observation). */
	double internal_computeObservationLikelihood(
		const mrpt::obs::CObservation& obs, const mrpt::poses::CPose3D& takenFrom) const override;
	bool internal_canComputeObservationLikelihood(
		const mrpt::obs::CObservation& obs) const override;
};
}  // namespace spf
