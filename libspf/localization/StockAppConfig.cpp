#include "libspf/localization/StockAppConfig.h"

#include <mrpt/config/CConfigFileMemory.h>

#include <fstream>

#include "libspf/core/Error.h"

namespace spf
{
namespace
{
const char* algorithmName(mrpt::bayes::CParticleFilter::TParticleFilterAlgorithm a)
{
	using P = mrpt::bayes::CParticleFilter;
	switch (a)
	{
		case P::pfStandardProposal: return "pfStandardProposal";
		case P::pfAuxiliaryPFStandard: return "pfAuxiliaryPFStandard";
		case P::pfAuxiliaryPFOptimal: return "pfAuxiliaryPFOptimal";
		default: return "pfOptimalProposal";
	}
}

const char* resamplingName(mrpt::bayes::CParticleFilter::TParticleResamplingAlgorithm r)
{
	using P = mrpt::bayes::CParticleFilter;
	switch (r)
	{
		case P::prMultinomial: return "prMultinomial";
		case P::prResidual: return "prResidual";
		case P::prStratified: return "prStratified";
		default: return "prSystematic";
	}
}
}  // namespace

void writeStockAppIni(
	const std::string& iniPath, const StockAppIniSetup& s, const TLocalizerOptions& o,
	const TSemanticLikelihoodOptions& likelihood)
{
	std::ofstream out(iniPath);
	if (!out) throw Error(iniPath + ": cannot write");
	const double half = o.initSigmaScale * s.firstFixSigma * 2.0;  // the box holds +-2 spreads
	out.precision(10);
	out << "# MRPT pf-localization configuration written by `spf localize --export-pf-ini`.\n"
		   "# Run: LD_PRELOAD=/abs/path/libspf.so pf-localization THIS.ini </dev/null\n\n"
		<< "[LocalizationExperiment]\n"
		<< "rawlog_file=" << s.semanticRawlogPath << "\n"
		<< "logOutput_dir=" << s.logOutputDir << "\n"
		<< "particles_count=" << o.initParticles << "\n"
		<< "# uniform box around the first GPS fix (mode 0 needs an occupancy grid)\n"
		<< "init_PDF_mode=1\n"
		<< "init_PDF_min_x=" << s.firstFix.x - half << "\ninit_PDF_max_x=" << s.firstFix.x + half << "\n"
		<< "init_PDF_min_y=" << s.firstFix.y - half << "\ninit_PDF_max_y=" << s.firstFix.y + half << "\n"
		<< "init_PDF_min_yaw_deg=-180\ninit_PDF_max_yaw_deg=180\n"
		<< "experimentRepetitions=1\nSAVE_STATS_ONLY=0\nSHOW_PROGRESS_IN_WINDOW=0\n"
		<< "SHOW_PROGRESS_3D_REAL_TIME=0\nGENERATE_LOG_INFO=1\nGENERATE_LOG_JOINT_H=0\n"
		<< "SAVE_LOG_FREQUENCY=1\n\n"
		<< "[PF_options]\n"
		<< "PF_algorithm=" << algorithmName(o.pf.PF_algorithm) << "\n"
		<< "resamplingMethod=" << resamplingName(o.pf.resamplingMethod) << "\n"
		<< "adaptiveSampleSize=" << (o.adaptiveSampleSize ? 1 : 0) << "\n"
		<< "BETA=" << o.pf.BETA << "\n"
		<< "sampleSize=1\n"
		<< "powFactor=" << o.pf.powFactor << "\n"
		<< "max_loglikelihood_dyn_range=" << o.pf.max_loglikelihood_dyn_range << "\n\n"
		<< "[KLD_options]\n"
		<< "KLD_binSize_XY=" << o.kld.KLD_binSize_XY << "\n"
		<< "KLD_binSize_PHI_deg=" << o.kld.KLD_binSize_PHI * 180.0 / M_PI << "\n"
		<< "KLD_delta=" << o.kld.KLD_delta << "\n"
		<< "KLD_epsilon=" << o.kld.KLD_epsilon << "\n"
		<< "KLD_minSampleSize=" << o.kld.KLD_minSampleSize << "\n"
		<< "KLD_maxSampleSize=" << o.kld.KLD_maxSampleSize << "\n"
		<< "KLD_minSamplesPerBin=" << o.kld.KLD_minSamplesPerBin << "\n\n"
		<< "# The motion model is in the rawlog's actions (written with the same options).\n\n"
		<< "[MetricMap]\n"
		<< "semanticWalls_count=1\n\n"
		<< "[MetricMap_semanticWalls_00_creationOpts]\n"
		<< "map_file=" << s.mapPath << "\n\n";
	mrpt::config::CConfigFileMemory lik;
	likelihood.saveToConfigFile(lik, "MetricMap_semanticWalls_00_likelihoodOpts");
	std::string text;
	lik.getContent(text);
	out << text << "\n";
	if (!out) throw Error(iniPath + ": write error");
}
}  // namespace spf
