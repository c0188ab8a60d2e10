#include "libspf/localization/SemanticFrontEnd.h"

#include <mrpt/poses/CPoint2D.h>
#include <yaml-cpp/yaml.h>

#include "libspf/core/Error.h"
#include "libspf/core/YamlSection.h"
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
TOptions loadValidated(YamlSection& cfg, const char* key)
{
	TOptions opts;
	cfg.options(key, opts);
	try
	{
		opts.validate();
	}
	catch (const std::exception& e)
	{
		cfg.fail(std::string(key) + ": " + e.what());
	}
	return opts;
}

// LiDAR-only semantics: trunks and posts detected in the scan, their classes resolved
// against the map around the filter's estimate, then every return labelled.
class LidarFrontEnd : public ISemanticFrontEnd
{
   public:
	LidarFrontEnd(YamlSection& cfg, const CSemanticWallMap& map)
	{
		auto detector = loadValidated<frontend::TLidarLandmarkDetectorOptions>(cfg, "detector");
		detector.resolveRowSpacing(map.geometry());
		m_detector = frontend::LidarLandmarkDetector(detector);
		m_builder = frontend::SemanticScanBuilder(loadValidated<frontend::TSemanticScanBuilderOptions>(cfg, "labelling"));

		frontend::MapClassifierOptions mc;
		YamlSection m = cfg.section("map_classifier");
		const bool useMap = m.getBool("enabled", true);
		mc.gate = m.getDouble("gate", mc.gate);
		mc.overrideDetectorClass = m.getBool("override_detector_class", mc.overrideDetectorClass);
		mc.dropUnmatched = m.getBool("drop_unmatched", mc.dropUnmatched);
		m.finish();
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
	explicit CameraFrontEnd(YamlSection& cfg)
	{
		m_masks = frontend::makeMaskSource(loadValidated<frontend::TMaskSourceOptions>(cfg, "masks"));
		m_projector = frontend::CameraLandmarkProjector(loadValidated<frontend::TCameraProjectorOptions>(cfg, "projection"));
		m_builder = frontend::SemanticScanBuilder(loadValidated<frontend::TSemanticScanBuilderOptions>(cfg, "labelling"));
		m_holdS = cfg.getDouble("hold_s", m_holdS);
		if (!(m_holdS >= 0)) cfg.fail("hold_s must be >= 0");
	}

	CObservationSemanticScan::Ptr process(const RawlogFrame& frame, const std::optional<mrpt::math::TPose2D>&) override
	{
		const double t = frame.stamp();
		if (frame.camera)
		{
			frontend::MaskRequest request;
			request.frameIndex = static_cast<long>(frame.index);
			m_landmarks = frontend::cameraLandmarks(*frame.camera, *m_masks, m_projector, request);
			m_landmarksTime = t;
			m_landmarksOdometry = frame.odometry ? std::optional(frame.odometry->odometry) : std::nullopt;
		}
		if (!frame.scan) return CObservationSemanticScan::Create();

		std::vector<frontend::BevLandmark> current;
		if (m_landmarksTime && t - *m_landmarksTime <= m_holdS) current = m_builder.selectClasses(carriedForward(frame));
		return makeObservation(m_builder.build(frontend::toPlanarScan(*frame.scan), current), current);
	}

	std::string name() const override { return "camera"; }
	frontend::MissingMaskFiles missingMaskFiles() const override { return m_masks->missingFiles(); }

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
	std::vector<frontend::BevLandmark> m_landmarks;
	std::optional<double> m_landmarksTime;
	std::optional<mrpt::poses::CPose2D> m_landmarksOdometry;
};
}  // namespace

std::unique_ptr<ISemanticFrontEnd> makeSemanticFrontEnd(
	const YAML::Node& cfg, std::shared_ptr<const CSemanticWallMap> map, const std::string& where)
{
	if (!cfg || !cfg.IsMap()) throw Error(where + ": missing section 'frontend' (with 'type: lidar' or 'type: camera')");
	YamlSection section(cfg, where + ": frontend");
	const auto type = section.getString("type", "");
	std::unique_ptr<ISemanticFrontEnd> frontEnd;
	if (type == "lidar") frontEnd = std::make_unique<LidarFrontEnd>(section, *map);
	else if (type == "camera")
		frontEnd = std::make_unique<CameraFrontEnd>(section);
	else
		section.fail("type must be 'lidar' or 'camera', not '" + type + "'");
	section.finish();
	return frontEnd;
}
}  // namespace spf
