#include "libspf/run/StockAppConfig.h"

#include <mrpt/config/CConfigFileMemory.h>

#include <mrpt/core/bits_math.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "libspf/core/AtomicFile.h"
#include "libspf/core/Error.h"

namespace spf
{
namespace
{
}  // namespace

mrpt::obs::CActionRobotMovement2D::TMotionModelOptions stockMotionModel(const TOdometryMotionOptions& m,
	const mrpt::poses::CPose2D& inc, double rotationScale, double rotationScaleStd)
{
	// OdometryMotionModel::propagate's std. devs. for this increment.
	const double dist = std::hypot(inc.x(), inc.y()), turned = std::abs(inc.phi());
	const double along = std::max(m.translation_sigma_min, m.translation_sigma_per_m * dist);
	const double side = std::max(m.translation_sigma_min, m.lateral_sigma_per_m * dist);
	const double rotation = std::max(mrpt::DEG2RAD(m.rotation_sigma_min_deg),
		std::hypot(m.rotation_sigma_per_rad * rotationScale * turned,
			mrpt::DEG2RAD(m.rotation_sigma_per_sqrt_m_deg) * std::sqrt(dist)));
	mrpt::obs::CActionRobotMovement2D::TMotionModelOptions o;
	o.modelSelection = mrpt::obs::CActionRobotMovement2D::mmGaussian;
	o.gaussianModel = {0, 0, 0, 0, std::max(along, side), std::hypot(rotation, rotationScaleStd * turned)};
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
		<< "# our filter's resampling: a fixed set, systematic resampling when the normalised ESS\n"
		<< "# drops below BETA (MRPT's KLD sampling resamples at every step, also on the GPS alone)\n"
		<< "PF_algorithm=pfStandardProposal\n"
		<< "resamplingMethod=prSystematic\n"
		<< "adaptiveSampleSize=0\n"
		<< "BETA=" << config.filter.resample_ess << "\n"
		<< "sampleSize=1\n"
		<< "powFactor=1\n"
		<< "max_loglikelihood_dyn_range=15\n\n"
		<< "# The motion model is in the rawlog's actions (our model's noise for each increment).\n\n"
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
