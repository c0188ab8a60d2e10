#pragma once
// One frame in, one estimate out: the front-end turns the frame into a semantic scan, the
// odometry gives the motion since the previous frame, the GPS fix (if any) is taken into the
// map frame, and the particle filter predicts, weights and resamples. This is the whole
// online localiser; files and terminals are the caller's business (LocalizationRun's sinks).

#include <mrpt/random/RandomGenerators.h>
#include <yaml-cpp/yaml.h>

#include <memory>
#include <optional>
#include <string>

#include "libspf/io/RawlogFrameReader.h"
#include "libspf/localization/OdometryTracker.h"
#include "libspf/localization/SemanticFrontEnd.h"
#include "libspf/localization/VineyardParticleFilter.h"

namespace spf
{
/** Every option of the localiser, one struct per component, from one YAML file: the sections
 * `frontend`, `likelihood` (the map's likelihood options: the map file holds none),
 * `filter`, `motion`, `gps`, `hypotheses`. Unknown sections or keys are errors. */
struct TLocalizerConfig
{
	YAML::Node frontend;  //!< given to makeSemanticFrontEnd
	TSemanticLikelihoodOptions likelihood;	//!< set on the map the localiser runs on
	TVineyardFilterOptions filter;
	TOdometryMotionOptions motion;
	TGpsErrorOptions gps;
	THypothesisOptions hypotheses;

	/** Reads a (resolved, `base:`-free) config; `where` names the file in errors. */
	void loadFromYaml(const YAML::Node& root, const std::string& where);
};

struct LocalizerStep
{
	bool initialised = false;  //!< false until the first GPS fix arrived
	/** The set's mean moved by the expected shift across the rows (VineyardParticleFilter::overCorridors). */
	FilterEstimate estimate;
	double ess = 1;	 //!< normalised ESS of the updated weights
	bool resampled = false;
	bool scanScored = false;  //!< the scan weighted the particles (enough motion since the last one)
	std::size_t hypotheses = 0;	 //!< shifted copies injected (or particles moved) this step
	WholeSetMove wholeSetMove = WholeSetMove::None;	 //!< the set moved one row over or turned round this step
	bool gpsUsed = false, gpsOutlier = false;
	std::optional<double> gpsResidual;	//!< |estimate - fix| [m] when this step had a fix
	std::optional<LocalFix> fix;  //!< the fix of this frame in the map frame
	std::optional<GeodeticPoint> geodeticFix;	//!< the same fix as received
	std::optional<mrpt::poses::CPose2D> odometryIncrement;
	CObservationSemanticScan::Ptr scan;	 //!< what the front-end made of the frame (no GPS attached)
	LikelihoodBreakdown atEstimate;	 //!< the likelihood terms at the set's own mean
	double timeFrontEndMs = 0, timeFilterMs = 0, timeLikelihoodMs = 0;
};

class Localizer
{
   public:
	/** `map` already carries the likelihood options to use (`config.likelihood`). */
	Localizer(std::shared_ptr<const CSemanticWallMap> map, const TLocalizerConfig& config, const std::string& where);

	/** One frame; the random engine is the caller's (one per run, seeded by it). */
	LocalizerStep step(const RawlogFrame& frame, mrpt::random::CRandomGenerator& rng);

	const VineyardParticleFilter& filter() const { return m_filter; }
	/** Keep the particles' ancestry for the smoothed trajectory (recorded data). */
	void keepGenealogy() { m_filter.keepGenealogy(); }
	std::string frontEndName() const { return m_frontEnd->name(); }
	frontend::MissingMaskFiles missingMaskFiles() const { return m_frontEnd->missingMaskFiles(); }

   private:
	std::shared_ptr<const CSemanticWallMap> m_map;
	TLocalizerConfig m_config;
	std::unique_ptr<ISemanticFrontEnd> m_frontEnd;
	VineyardParticleFilter m_filter;
	OdometryTracker m_odometry;
	std::optional<mrpt::math::TPose2D> m_prior;
};
}  // namespace spf
