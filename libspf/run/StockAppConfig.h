#pragma once
// Writes the ini with which MRPT's stock `pf-localization` app localises the semantic rawlog
// exported by `spf localize`: the same map and likelihood options (the GPS term inside the
// map's likelihood, with the fix's stated sigma), MRPT's particle filter with our filter's
// particle count and resampling rule, and an initial box around the first GPS fix (the stock
// app cannot initialise from a fix itself). It is not the same filter: MRPT's particles carry
// only a pose, so the odometry calibration reaches it only through the exported actions
// (corrected by spf's causal estimate of the rotation scale, with our motion model's noise)
// and the GPS bias not at all (docs/localization.md, "The stock app").

#include <mrpt/math/TPoint2D.h>
#include <mrpt/obs/CActionRobotMovement2D.h>

#include <string>

#include "libspf/likelihood/SemanticLikelihood.h"
#include "libspf/localization/Localizer.h"

namespace spf
{
struct StockAppIniSetup
{
	std::string mapPath;  //!< absolute path of the .spfmap file
	std::string semanticRawlogPath;	 //!< written by spf localize --export-semantic-rawlog
	std::string logOutputDir;
	mrpt::math::TPoint2D firstFix;	//!< first GPS fix in the map frame
	double firstFixSigma = 1.0;	 //!< its stated sigma [m]
};

/** The motion model of one exported action: MRPT's Gaussian model (per step, std. devs.
 * min + a1 d + a2 |dphi| in x and y, min + a3 d + a4 |dphi| in heading, d the distance) with
 * the noise our model draws for this increment: the coefficients are zero and the minimums
 * carry our std. devs. (the larger of along and sideways, the heading's with its random walk
 * per sqrt(m), which no per-metre coefficient can express), the heading change corrected by
 * `rotationScale` and its uncertainty `rotationScaleStd` added. MRPT rebuilds the Gaussian of
 * every action from these when it reads the rawlog. */
mrpt::obs::CActionRobotMovement2D::TMotionModelOptions stockMotionModel(const TOdometryMotionOptions& motion,
	const mrpt::poses::CPose2D& odometryIncrement, double rotationScale, double rotationScaleStd);

/** The ini, with the config's likelihood options in [MetricMap]'s `_likelihoodOpts` section
 * (the map file holds none). Written whole or not at all; throws spf::Error if it cannot be. */
void writeStockAppIni(const std::string& iniPath, const StockAppIniSetup& setup, const TLocalizerConfig& config);
}  // namespace spf
