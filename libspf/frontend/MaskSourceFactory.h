#pragma once
// Chooses and configures a mask source from options (ini / YAML keys), and the one-call camera
// path: observation -> masks -> BEV landmarks in the robot frame.

#include <mrpt/config/CLoadableOptions.h>

#include <memory>

#include "libspf/frontend/CameraLandmarkProjector.h"
#include "libspf/frontend/InstanceMask.h"

namespace spf::frontend
{
struct TMaskSourceOptions : public mrpt::config::CLoadableOptions
{
	std::string source = "rawlog";	//!< rawlog | png | yolo
	std::string space = "auto";	 //!< auto | depth | colour (auto: rawlog decides by size; png/yolo: colour)
	// png
	std::string directory;	//!< folder of <key>.png + <key>.csv
	int indexDigits = 5;  //!< zero padding of frame indices used as keys
	// yolo
	std::string model;	//!< ONNX file
	int inputWidth = 640, inputHeight = 640;
	double confidence = 0.25, nms = 0.45, maskThreshold = 0.5;
	bool agnosticNms = false;
	std::string classes = "pole,trunk";	 //!< model class index -> trunk | pole | - (ignored)
	int maxDetections = 100;

	void loadFromConfigFile(const mrpt::config::CConfigFileBase& source, const std::string& section) override;
	void dumpToTextStream(std::ostream& out) const override;
	void validate() const;
};

/** Throws spf::Error for unknown sources/spaces, a missing directory or model. */
std::unique_ptr<IMaskSource> makeMaskSource(const TMaskSourceOptions& opts);

/** Masks of the observation's frame (request.obs is set to `obs`) projected to BEV landmarks. */
std::vector<BevLandmark> cameraLandmarks(const mrpt::obs::CObservation3DRangeScan& obs, IMaskSource& masks,
	const CameraLandmarkProjector& projector, MaskRequest request = {}, CameraProjectionStats* stats = nullptr);

}  // namespace spf::frontend
