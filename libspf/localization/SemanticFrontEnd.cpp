#include "libspf/localization/SemanticFrontEnd.h"

#include <mrpt/poses/CPoint2D.h>
#include <yaml-cpp/yaml.h>

#include <set>

#include "libspf/core/Error.h"
#include "libspf/core/YamlOptions.h"
#include "libspf/frontend/CameraLandmarkProjector.h"
#include "libspf/frontend/LidarLandmarkDetector.h"
#include "libspf/frontend/MaskSourceFactory.h"
#include "libspf/frontend/MapLandmarkClassifier.h"
#include "libspf/frontend/PlanarScan.h"
#include "libspf/frontend/SemanticScanBuilder.h"
#include "libspf/map/CSemanticWallMap.h"

namespace spf
{
namespace
{
// The observation of a frame: the labelled beams plus the landmark centres behind them.
CObservationSemanticScan::Ptr makeObservation(
	const frontend::SemanticScanData& data, const std::vector<frontend::BevLandmark>& landmarks)
{
	auto obs = CObservationSemanticScan::Create();
	data.fillObservation(*obs);
	for (const auto& l : landmarks)
		obs->landmarks.push_back(
			{static_cast<float>(l.x), static_cast<float>(l.y), l.cls.value_or(LandmarkClass::Background)});
	obs->sensorLabel = "SEMANTIC";
	return obs;
}

// A front-end options struct from its sub-section of the config, validated.
template <typename TOptions>
TOptions loadValidated(const YAML::Node& cfg, const char* key, const std::string& where)
{
	TOptions opts;
	loadOptionsFromYaml(opts, cfg[key], where + ": frontend." + key);
	opts.validate();
	return opts;
}

// A scalar of the config, or the default when absent; a value of the wrong type is an
// error (yaml-cpp's as<T>(fallback) would silently return the fallback).
template <typename T>
T valueOr(const YAML::Node& node, const char* key, T fallback, const std::string& where)
{
	const YAML::Node v = node[key];
	if (!v) return fallback;
	try
	{
		return v.as<T>();
	}
	catch (const YAML::Exception&)
	{
		throw Error(where + ": bad value for '" + key + "'");
	}
}

void rejectUnknownKeys(const YAML::Node& section, const std::set<std::string>& known, const std::string& where)
{
	for (const auto& kv : section)
		if (!known.count(kv.first.as<std::string>()))
			throw Error(where + ": unknown key '" + kv.first.as<std::string>() + "'");
}

// LiDAR-only semantics: trunks and posts detected in the scan, their classes resolved
// against the map around the filter's estimate, then every return labelled.
class LidarFrontEnd : public ISemanticFrontEnd
{
   public:
	LidarFrontEnd(const YAML::Node& cfg, const CSemanticWallMap& map, const std::string& where)
	{
		rejectUnknownKeys(cfg, {"type", "detector", "labelling", "map_classifier"}, where + ": frontend");
		m_detector = frontend::LidarLandmarkDetector(
			loadValidated<frontend::TLidarLandmarkDetectorOptions>(cfg, "detector", where));
		m_builder =
			frontend::SemanticScanBuilder(loadValidated<frontend::TSemanticScanBuilderOptions>(cfg, "labelling", where));

		frontend::MapClassifierOptions mc;
		bool useMap = true;
		if (const auto m = cfg["map_classifier"])
		{
			rejectUnknownKeys(m, {"enabled", "gate", "override_detector_class", "drop_unmatched"},
				where + ": frontend.map_classifier");
			const std::string w = where + ": frontend.map_classifier";
			useMap = valueOr(m, "enabled", useMap, w);
			mc.gate = valueOr(m, "gate", mc.gate, w);
			mc.overrideDetectorClass = valueOr(m, "override_detector_class", mc.overrideDetectorClass, w);
			mc.dropUnmatched = valueOr(m, "drop_unmatched", mc.dropUnmatched, w);
		}
		if (useMap) m_classifier.emplace(map.geometry().landmarks, mc);
	}

	CObservationSemanticScan::Ptr process(
		const RawlogFrame& frame, const std::optional<mrpt::math::TPose2D>& posePrior) override
	{
		if (!frame.scan) return CObservationSemanticScan::Create();
		const frontend::PlanarScan scan = frontend::toPlanarScan(*frame.scan);
		std::vector<frontend::BevLandmark> landmarks = m_detector.detect(scan);
		// Before the filter has an estimate the classes cannot come from the map; the
		// builder's unknown-class policy decides then.
		if (m_classifier && posePrior) m_classifier->classify(landmarks, mrpt::poses::CPose2D(*posePrior));
		landmarks = m_builder.selectClasses(std::move(landmarks));
		return makeObservation(m_builder.build(scan, landmarks), landmarks);
	}

	std::string name() const override { return "lidar"; }

   private:
	frontend::LidarLandmarkDetector m_detector;
	frontend::SemanticScanBuilder m_builder;
	std::optional<frontend::MapLandmarkClassifier> m_classifier;
};
// Camera semantics (paper III-A/B): instance masks + depth -> BEV landmarks -> labelled
// LiDAR beams. The camera runs slower than the LiDAR and sees only ahead, so the landmarks
// of the last camera frame are carried forward by odometry for a short while.
class CameraFrontEnd : public ISemanticFrontEnd
{
   public:
	CameraFrontEnd(const YAML::Node& cfg, const std::string& where)
	{
		rejectUnknownKeys(cfg, {"type", "masks", "projection", "labelling", "hold_s"}, where + ": frontend");
		m_masks = frontend::makeMaskSource(loadValidated<frontend::TMaskSourceOptions>(cfg, "masks", where));
		m_projector = frontend::CameraLandmarkProjector(
			loadValidated<frontend::TCameraProjectorOptions>(cfg, "projection", where));
		m_builder =
			frontend::SemanticScanBuilder(loadValidated<frontend::TSemanticScanBuilderOptions>(cfg, "labelling", where));
		m_holdS = valueOr(cfg, "hold_s", m_holdS, where + ": frontend");
		if (!(m_holdS >= 0)) throw Error(where + ": frontend.hold_s must be >= 0");
	}

	CObservationSemanticScan::Ptr process(const RawlogFrame& frame, const std::optional<mrpt::math::TPose2D>&) override
	{
		const double t = frame.stamp();
		if (frame.camera)
		{
			frontend::MaskRequest request;
			request.frameIndex = static_cast<long>(m_frameIndex);
			m_landmarks = frontend::cameraLandmarks(*frame.camera, *m_masks, m_projector, request);
			m_landmarksTime = t;
			m_landmarksOdometry = frame.odometry ? std::optional(frame.odometry->odometry) : std::nullopt;
		}
		++m_frameIndex;
		if (!frame.scan) return CObservationSemanticScan::Create();

		std::vector<frontend::BevLandmark> current;
		if (m_landmarksTime && t - *m_landmarksTime <= m_holdS) current = m_builder.selectClasses(carriedForward(frame));
		return makeObservation(m_builder.build(frontend::toPlanarScan(*frame.scan), current), current);
	}

	std::string name() const override { return "camera"; }

   private:
	// The held landmarks in the current robot frame: p_now = (odom_now - odom_then) (+) p_then.
	std::vector<frontend::BevLandmark> carriedForward(const RawlogFrame& frame) const
	{
		if (!m_landmarksOdometry || !frame.odometry) return m_landmarks;
		const mrpt::poses::CPose2D thenInNow = *m_landmarksOdometry - frame.odometry->odometry;
		std::vector<frontend::BevLandmark> out = m_landmarks;
		for (auto& l : out)
		{
			const auto p = thenInNow + mrpt::poses::CPoint2D(l.x, l.y);
			l.x = p.x();
			l.y = p.y();
		}
		return out;
	}

	std::unique_ptr<frontend::IMaskSource> m_masks;
	frontend::CameraLandmarkProjector m_projector;
	frontend::SemanticScanBuilder m_builder;
	double m_holdS = 0.5;
	std::size_t m_frameIndex = 0;
	std::vector<frontend::BevLandmark> m_landmarks;
	std::optional<double> m_landmarksTime;
	std::optional<mrpt::poses::CPose2D> m_landmarksOdometry;
};
}  // namespace

std::unique_ptr<ISemanticFrontEnd> makeSemanticFrontEnd(
	const YAML::Node& cfg, std::shared_ptr<const CSemanticWallMap> map, const std::string& where)
{
	if (!cfg || !cfg.IsMap()) throw Error(where + ": missing section 'frontend' (with 'type: lidar' or 'type: camera')");
	const auto type = cfg["type"].as<std::string>("");
	if (type == "lidar") return std::make_unique<LidarFrontEnd>(cfg, *map, where);
	if (type == "camera") return std::make_unique<CameraFrontEnd>(cfg, where);
	throw Error(where + ": frontend.type must be 'lidar' or 'camera', not '" + type + "'");
}
}  // namespace spf
