#pragma once
// Writes the ini with which MRPT's stock `pf-localization` app runs our map and likelihood on
// the semantic rawlog of `spf localize`: the same map and likelihood options, the same PF/KLD
// options, and an initial box around the first GPS fix (the stock app cannot initialise from a
// fix itself). It is not the same filter: the stock app starts from that box with a uniform
// heading, has no heading-from-motion, no corridor shadows and no re-seeding, steps on every
// frame, and seeds its generator from the clock (docs/localization.md, "The stock MRPT
// pf-localization app").

#include <mrpt/math/TPoint2D.h>

#include <string>

#include "libspf/likelihood/SemanticLikelihood.h"
#include "libspf/localization/TLocalizerOptions.h"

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

/** Throws spf::Error if the file cannot be written. */
void writeStockAppIni(
	const std::string& iniPath, const StockAppIniSetup& setup, const TLocalizerOptions& options,
	const TSemanticLikelihoodOptions& likelihood);
}  // namespace spf
