#pragma once
// Writes the ini with which MRPT's stock `pf-localization` app localises the semantic rawlog
// exported by `spf localize`: the same map and likelihood options (the GPS term inside the
// map's likelihood, with the fix's stated sigma), MRPT's own KLD particle filter, and an
// initial box around the first GPS fix (the stock app cannot initialise from a fix itself).
// It is not the same filter: MRPT's particles carry only a pose, so the odometry calibration
// reaches it only through the exported actions (corrected by spf's causal estimate of the
// rotation scale) and the GPS bias not at all (docs/localization.md, "The stock app").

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

/** The motion model of the exported actions: MRPT's Gaussian model with the noise of ours. */
mrpt::obs::CActionRobotMovement2D::TMotionModelOptions stockMotionModel(const TOdometryMotionOptions& motion);

/** The ini, with the config's likelihood options in [MetricMap]'s `_likelihoodOpts` section
 * (the map file holds none). Written whole or not at all; throws spf::Error if it cannot be. */
void writeStockAppIni(const std::string& iniPath, const StockAppIniSetup& setup, const TLocalizerConfig& config);
}  // namespace spf
