#include "libspf/run/StockAppConfig.h"

#include <mrpt/config/CConfigFileMemory.h>

#include <mrpt/core/bits_math.h>

#include <sstream>

#include "libspf/core/AtomicFile.h"
#include "libspf/core/Error.h"

namespace spf
{
namespace
{
// MRPT's KLD filter as the paper ran it (80-500 particles).
constexpr int kStockMinParticles = 80, kStockMaxParticles = 500;
}  // namespace

mrpt::obs::CActionRobotMovement2D::TMotionModelOptions stockMotionModel(const TOdometryMotionOptions& m)
{
	mrpt::obs::CActionRobotMovement2D::TMotionModelOptions o;
	o.modelSelection = mrpt::obs::CActionRobotMovement2D::mmGaussian;
	o.gaussianModel.a1 = static_cast<float>(m.translation_sigma_per_m);
	o.gaussianModel.a2 = 0;
	o.gaussianModel.a3 = static_cast<float>(mrpt::DEG2RAD(m.rotation_sigma_per_sqrt_m_deg));
	o.gaussianModel.a4 = static_cast<float>(m.rotation_sigma_per_rad);
	o.gaussianModel.minStdXY = static_cast<float>(m.translation_sigma_min);
	o.gaussianModel.minStdPHI = static_cast<float>(mrpt::DEG2RAD(m.rotation_sigma_min_deg));
	return o;
}

void writeStockAppIni(const std::string& iniPath, const StockAppIniSetup& s, const TLocalizerConfig& config)
{
	std::ostringstream out;
	const double half = config.filter.init_sigma_scale * s.firstFixSigma * 2.0;  // the box holds +-2 spreads
	out.precision(10);
	out << "# MRPT pf-localization configuration written by `spf localize --export-pf-ini`.\n"
		   "# Run: LD_PRELOAD=/abs/path/libspf.so pf-localization THIS.ini </dev/null\n\n"
		<< "[LocalizationExperiment]\n"
		<< "rawlog_file=" << s.semanticRawlogPath << "\n"
		<< "logOutput_dir=" << s.logOutputDir << "\n"
		<< "particles_count=" << config.filter.init_particles << "\n"
		<< "# uniform box around the first GPS fix (mode 0 needs an occupancy grid)\n"
		<< "init_PDF_mode=1\n"
		<< "init_PDF_min_x=" << s.firstFix.x - half << "\ninit_PDF_max_x=" << s.firstFix.x + half << "\n"
		<< "init_PDF_min_y=" << s.firstFix.y - half << "\ninit_PDF_max_y=" << s.firstFix.y + half << "\n"
		<< "init_PDF_min_yaw_deg=-180\ninit_PDF_max_yaw_deg=180\n"
		<< "experimentRepetitions=1\nSAVE_STATS_ONLY=0\nSHOW_PROGRESS_IN_WINDOW=0\n"
		<< "SHOW_PROGRESS_3D_REAL_TIME=0\nGENERATE_LOG_INFO=1\nGENERATE_LOG_JOINT_H=0\n"
		<< "SAVE_LOG_FREQUENCY=1\n\n"
		<< "[PF_options]\n"
		<< "PF_algorithm=pfStandardProposal\n"
		<< "resamplingMethod=prMultinomial\n"
		<< "adaptiveSampleSize=1\n"
		<< "BETA=0.5\n"
		<< "sampleSize=1\n"
		<< "powFactor=1\n"
		<< "max_loglikelihood_dyn_range=15\n\n"
		<< "[KLD_options]\n"
		<< "KLD_binSize_XY=0.2\n"
		<< "KLD_binSize_PHI_deg=5\n"
		<< "KLD_delta=0.02\n"
		<< "KLD_epsilon=0.02\n"
		<< "KLD_minSampleSize=" << kStockMinParticles << "\n"
		<< "KLD_maxSampleSize=" << kStockMaxParticles << "\n"
		<< "KLD_minSamplesPerBin=0\n\n"
		<< "# The motion model is in the rawlog's actions (written with the same options).\n\n"
		<< "[MetricMap]\n"
		<< "semanticWalls_count=1\n\n"
		<< "[MetricMap_semanticWalls_00_creationOpts]\n"
		<< "map_file=" << s.mapPath << "\n\n";
	mrpt::config::CConfigFileMemory lik;
	config.likelihood.saveToConfigFile(lik, "MetricMap_semanticWalls_00_likelihoodOpts");
	std::string text;
	lik.getContent(text);
	out << text << "\n";
	writeFileAtomically(iniPath, out.str());
}
}  // namespace spf
