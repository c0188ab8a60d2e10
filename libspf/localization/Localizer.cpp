#include "libspf/localization/Localizer.h"

#include <chrono>
#include <cmath>
#include <set>

#include "libspf/core/Error.h"
#include "libspf/core/YamlSection.h"
#include "libspf/map/CSemanticWallMap.h"
#include "libspf/obs/GpsFix.h"

namespace spf
{
namespace
{
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

template <typename TOptions>
void loadSection(TOptions& options, const YAML::Node& root, const char* name, const std::string& where)
{
	try
	{
		loadOptionsFromYaml(options, root[name], where + ": " + name);
		options.validate();
	}
	catch (const Error& e)
	{
		const std::string msg = e.what();
		// The options' own messages start with their section name; the file is added here.
		throw Error(msg.rfind(where, 0) == 0 ? msg : where + ": " + msg);
	}
}
}  // namespace

void TLocalizerConfig::loadFromYaml(const YAML::Node& root, const std::string& where)
{
	if (!root || !root.IsMap()) throw Error(where + ": a localiser config must be a YAML mapping");
	static const std::set<std::string> sections = {"frontend", "likelihood", "filter", "motion", "gps", "hypotheses"};
	for (const auto& kv : root)
		if (const auto key = keyText(kv.first, where); !sections.count(key))
			throw Error(where + ": unknown top-level key '" + key +
				"' (sections: frontend, likelihood, filter, motion, gps, hypotheses)");
	if (!root["frontend"]) throw Error(where + ": no 'frontend' section (type: lidar or camera, docs/frontend.md)");
	frontend = root["frontend"];
	loadSection(likelihood, root, "likelihood", where);
	loadSection(filter, root, "filter", where);
	loadSection(motion, root, "motion", where);
	loadSection(gps, root, "gps", where);
	loadSection(hypotheses, root, "hypotheses", where);
}

Localizer::Localizer(std::shared_ptr<const CSemanticWallMap> map, const TLocalizerConfig& config, const std::string& where)
	: m_map(map),
	  m_config(config),
	  m_frontEnd(makeSemanticFrontEnd(config.frontend, map, where)),
	  m_filter(map, config.filter, config.motion, config.gps, config.hypotheses)
{
}

LocalizerStep Localizer::step(const RawlogFrame& frame, mrpt::random::CRandomGenerator& rng)
{
	LocalizerStep out;
	if (frame.odometry) out.odometryIncrement = m_odometry.update(frame.odometry->odometry);
	if (frame.gps)
		if (const auto fix = readGpsFix(*frame.gps, m_config.gps.uere_m))
		{
			const auto enu = m_map->geometry().origin.toLocal(fix->position);
			if (std::isfinite(enu.x) && std::isfinite(enu.y))
			{
				out.fix = LocalFix{{enu.x, enu.y}, m_config.gps.fixSigma(fix->sigma_m)};
				out.geodeticFix = fix->position;
			}
		}

	const auto tf0 = Clock::now();
	out.scan = m_frontEnd->process(frame, m_prior);
	out.scan->timestamp = frame.timestamp;
	out.timeFrontEndMs = msSince(tf0);

	if (!m_filter.initialised())
	{
		if (!out.fix) return out;  // wait for the first fix: never start from anything else
		m_filter.initialise(*out.fix, rng);
	}
	const auto t0 = Clock::now();
	// No odometry: a zero increment, whose minimum noise keeps the set alive.
	const auto increment = out.odometryIncrement.value_or(mrpt::poses::CPose2D());
	m_filter.predict(increment, rng);
	out.scanScored = m_filter.scanDue(increment);
	const auto stats = m_filter.update(frame.stamp(), out.scanScored ? out.scan.get() : nullptr, out.fix);
	const FilterEstimate ofTheSet = m_filter.estimate();
	// Before this step's move, whose evidence it weighs.
	out.estimate = m_filter.overCorridors(ofTheSet);
	out.resampled = m_filter.resampleIfNeeded(rng);
	out.hypotheses = m_filter.injectHypotheses(rng);
	out.wholeSetMove = m_filter.lastWholeSetMove();
	out.timeFilterMs = msSince(t0);
	out.timeLikelihoodMs = stats.likelihoodMs;
	out.ess = stats.ess;
	out.gpsUsed = stats.gpsUsed;
	out.gpsOutlier = stats.gpsOutlier;
	if (out.fix)
		out.gpsResidual = std::hypot(out.estimate.pose.x - out.fix->position.x, out.estimate.pose.y - out.fix->position.y);
	// The scan is judged, and the next one's classes resolved, where the set is.
	m_map->evaluate(*out.scan, mrpt::poses::CPose2D(ofTheSet.pose), &out.atEstimate);
	out.initialised = true;
	m_prior = ofTheSet.pose;
	return out;
}
}  // namespace spf
