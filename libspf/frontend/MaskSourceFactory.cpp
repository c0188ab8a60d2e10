#include "libspf/frontend/MaskSourceFactory.h"

#include <mrpt/config/CConfigFileBase.h>

#include <ostream>

#include "libspf/core/Error.h"
#include "libspf/core/YamlSection.h"
#include "libspf/frontend/PngMaskSource.h"
#include "libspf/frontend/RawlogMaskSource.h"
#include "libspf/frontend/YoloSegMaskSource.h"

namespace spf::frontend
{
void TMaskSourceOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& c, const std::string& s)
{
	MRPT_LOAD_CONFIG_VAR(source, string, c, s);
	MRPT_LOAD_CONFIG_VAR(space, string, c, s);
	MRPT_LOAD_CONFIG_VAR(directory, string, c, s);
	indexDigits = readInteger(c, s, "index_digits", indexDigits);
	MRPT_LOAD_CONFIG_VAR(model, string, c, s);
	inputWidth = readInteger(c, s, "input_width", inputWidth);
	inputHeight = readInteger(c, s, "input_height", inputHeight);
	confidence = readNumber(c, s, "confidence", confidence);
	nms = readNumber(c, s, "nms", nms);
	maskThreshold = readNumber(c, s, "mask_threshold", maskThreshold);
	agnosticNms = readBoolean(c, s, "agnostic_nms", agnosticNms);
	MRPT_LOAD_CONFIG_VAR(classes, string, c, s);
	maxDetections = readInteger(c, s, "max_detections", maxDetections);
	validate();
}

void TMaskSourceOptions::dumpToTextStream(std::ostream& o) const
{
	o << "source=" << source << " space=" << space << " directory=" << directory << " indexDigits=" << indexDigits
	  << " model=" << model << " input=" << inputWidth << "x" << inputHeight << " confidence=" << confidence
	  << " nms=" << nms << " maskThreshold=" << maskThreshold << " agnosticNms=" << agnosticNms
	  << " classes=" << classes << " maxDetections=" << maxDetections << "\n";
}

void TMaskSourceOptions::validate() const
{
	if (source != "rawlog" && source != "png" && source != "yolo")
		throw Error("mask source must be rawlog, png or yolo (got '" + source + "')");
	if (space != "auto" && space != "depth" && space != "colour" && space != "color")
		throw Error("mask space must be auto, depth or colour (got '" + space + "')");
	if (source == "png" && directory.empty()) throw Error("mask source png: 'directory' is required");
	if (source == "yolo" && model.empty()) throw Error("mask source yolo: 'model' (an ONNX file) is required");
	if (!(confidence >= 0 && confidence <= 1) || !(nms > 0 && nms <= 1) || !(maskThreshold > 0 && maskThreshold < 1))
		throw Error("mask source yolo: confidence in [0,1], nms in (0,1], mask_threshold in (0,1)");
	if (maxDetections < 1) throw Error("mask source yolo: max_detections must be >= 1");
	parseYoloClassMap(classes);
}

std::unique_ptr<IMaskSource> makeMaskSource(const TMaskSourceOptions& o)
{
	o.validate();
	std::optional<MaskImageSpace> space;
	if (o.space == "depth") space = MaskImageSpace::Depth;
	if (o.space == "colour" || o.space == "color") space = MaskImageSpace::Colour;
	if (o.source == "rawlog") return std::make_unique<RawlogMaskSource>(space);
	if (o.source == "png")
	{
		PngMaskSourceOptions p;
		p.space = space.value_or(MaskImageSpace::Colour);
		p.indexDigits = o.indexDigits;
		return std::make_unique<PngMaskSource>(o.directory, p);
	}
	if (space == MaskImageSpace::Depth) throw Error("mask source yolo: the model runs on the colour image (space colour)");
	YoloSegSourceOptions y;
	y.modelPath = o.model;
	y.inputWidth = o.inputWidth;
	y.inputHeight = o.inputHeight;
	y.decode.confidenceThreshold = float(o.confidence);
	y.decode.nmsThreshold = float(o.nms);
	y.decode.maskThreshold = float(o.maskThreshold);
	y.decode.classAgnosticNms = o.agnosticNms;
	y.decode.maxDetections = o.maxDetections;
	y.decode.classMap = parseYoloClassMap(o.classes);
	return std::make_unique<YoloSegMaskSource>(y);
}

std::vector<BevLandmark> cameraLandmarks(const mrpt::obs::CObservation3DRangeScan& obs, IMaskSource& masks,
	const CameraLandmarkProjector& projector, MaskRequest request, CameraProjectionStats* stats)
{
	request.obs = &obs;
	const InstanceMaskSet set = masks.masksFor(request);
	if (set.masks.empty())
	{
		if (stats) *stats = {};
		return {};
	}
	return projector.project(cameraFrameFrom(obs), set, stats);
}
}  // namespace spf::frontend
