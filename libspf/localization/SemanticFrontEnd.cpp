#include "libspf/localization/SemanticFrontEnd.h"

#include <yaml-cpp/yaml.h>

#include <set>

#include "libspf/core/Error.h"
#include "libspf/core/YamlOptions.h"
#include "libspf/frontend/LidarLandmarkDetector.h"
#include "libspf/frontend/MapLandmarkClassifier.h"
#include "libspf/frontend/PlanarScan.h"
#include "libspf/frontend/SemanticScanBuilder.h"
#include "libspf/map/CSemanticWallMap.h"

namespace spf
{
namespace
{
CObservationSemanticScan::Ptr toObservation(const frontend::SemanticScanData& data)
{
	auto obs = CObservationSemanticScan::Create();
	obs->sensorLabel = "SEMANTIC";
	obs->sensorPose = data.sensorPose;
	obs->maxRange = data.maxRange;
	obs->beams.reserve(data.beams.size());
	for (const auto& b : data.beams) obs->beams.push_back({b.range, b.bearing, b.cls});
	return obs;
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
		frontend::TLidarLandmarkDetectorOptions det;
		loadOptionsFromYaml(det, cfg["detector"], where + ": frontend.detector");
		det.validate();
		m_detector = frontend::LidarLandmarkDetector(det);
		frontend::TSemanticScanBuilderOptions lab;
		loadOptionsFromYaml(lab, cfg["labelling"], where + ": frontend.labelling");
		lab.validate();
		m_builder = frontend::SemanticScanBuilder(lab);

		frontend::MapClassifierOptions mc;
		bool useMap = true;
		if (const auto m = cfg["map_classifier"])
		{
			rejectUnknownKeys(m, {"enabled", "gate", "override_detector_class", "drop_unmatched"},
				where + ": frontend.map_classifier");
			useMap = m["enabled"].as<bool>(useMap);
			mc.gate = m["gate"].as<double>(mc.gate);
			mc.overrideDetectorClass = m["override_detector_class"].as<bool>(mc.overrideDetectorClass);
			mc.dropUnmatched = m["drop_unmatched"].as<bool>(mc.dropUnmatched);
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
		return toObservation(m_builder.build(scan, landmarks));
	}

	std::string name() const override { return "lidar"; }

   private:
	frontend::LidarLandmarkDetector m_detector;
	frontend::SemanticScanBuilder m_builder;
	std::optional<frontend::MapLandmarkClassifier> m_classifier;
};
}  // namespace

std::unique_ptr<ISemanticFrontEnd> makeSemanticFrontEnd(
	const YAML::Node& cfg, std::shared_ptr<const CSemanticWallMap> map, const std::string& where)
{
	if (!cfg || !cfg.IsMap()) throw Error(where + ": missing section 'frontend' (with 'type: lidar' or 'type: camera')");
	const auto type = cfg["type"].as<std::string>("");
	if (type == "lidar") return std::make_unique<LidarFrontEnd>(cfg, *map, where);
	throw Error(where + ": frontend.type must be 'lidar' or 'camera', not '" + type + "'");
}
}  // namespace spf
