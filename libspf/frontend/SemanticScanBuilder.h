#pragma once
// Beam labelling (paper III-B): every LiDAR return within R_sem of a detected landmark takes
// that landmark's class (the nearest one), every other return is background. Frames without
// detections still yield their background beams. Optionally the background beams are thinned
// to an evenly spaced subset, so that a few semantic beams are not outvoted.

#include <mrpt/config/CLoadableOptions.h>

#include <optional>
#include <vector>

#include "libspf/frontend/FrontendTypes.h"
#include "libspf/frontend/PlanarScan.h"

namespace spf::frontend
{
/** What to do with a landmark whose class the front-end could not tell. */
enum class UnknownClassPolicy
{
	Drop,  //!< ignore it (its beams stay background)
	Trunk,	//!< label its beams trunk
	Pole  //!< label its beams pole
};

struct TSemanticScanBuilderOptions : public mrpt::config::CLoadableOptions
{
	double maxRange = 4.0;	//!< [m] returns beyond are not used (the paper's code: 4 m)
	double minRange = 0.0;	//!< [m] returns closer are not used (besides the scanner's own limits)
	double semanticRadius = 0.5;  //!< R_sem [m]: beams ending this close to a landmark take its class
	/** At most this many background beams, evenly spaced over the scan; 0 = keep all. */
	unsigned maxBackgroundBeams = 120;
	/** Beams with no return within max_range (none at all, or a farther one), evenly spaced,
	 * at most this many, kept as free-space beams (range +inf): the likelihood then charges a
	 * pose whose map puts a wall across them. 0: none kept. */
	unsigned freeBeams = 0;
	UnknownClassPolicy unknownClass = UnknownClassPolicy::Drop;
	/** Ablation of one class (ini/YAML key `classes`: all | pole | trunk): only landmarks of
	 * this class (after the unknown-class policy) are kept, as if the detector knew no other;
	 * the beams on the others stay background. Empty = all. */
	std::optional<LandmarkClass> onlyClass;

	void loadFromConfigFile(const mrpt::config::CConfigFileBase& source,
		const std::string& section) override;
	void dumpToTextStream(std::ostream& out) const override;
	void validate() const;
};

class SemanticScanBuilder
{
   public:
	explicit SemanticScanBuilder(TSemanticScanBuilderOptions opts = {});
	const TSemanticScanBuilderOptions& options() const { return m_opts; }

	/** `landmarksInRobotFrame`: BEV landmarks (base frame). Beam endpoints are taken to the
	 * robot frame through scan.sensorPose before the distance test; the output bearings stay in
	 * the sensor frame. */
	SemanticScanData build(const PlanarScan& scan, const std::vector<BevLandmark>& landmarksInRobotFrame) const;

	/** The landmarks `onlyClass` keeps (all of them without it): what the front-ends pass on to
	 * build() and to the point-landmark term. */
	std::vector<BevLandmark> selectClasses(std::vector<BevLandmark> landmarks) const;

   private:
	TSemanticScanBuilderOptions m_opts;
};

UnknownClassPolicy parseUnknownClassPolicy(const std::string& s);  //!< "drop" | "trunk" | "pole"

}  // namespace spf::frontend
