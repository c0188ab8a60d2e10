#pragma once
// Decoding of a YOLO (v8/v9/v11-style, Ultralytics ONNX export) instance-segmentation output:
//   output0: [1, 4 + nc + nm, N] (or transposed [1, N, 4 + nc + nm]) — per candidate the box
//            (cx, cy, w, h in network-input pixels), nc class scores (no objectness), and nm
//            mask coefficients;
//   output1: [1, nm, mh, mw] — the mask prototypes (mh = input height / 4 typically).
// Steps: best class per candidate, confidence threshold, per-class (or agnostic) NMS, mask =
// sigmoid(coefficients . prototypes), cropped to the box, mapped back through the letterbox
// to the original image and thresholded.

#include <opencv2/core.hpp>

#include <optional>
#include <vector>

#include "libspf/frontend/InstanceMask.h"

namespace spf::frontend
{
/** How the original image was fitted into the network input (aspect-preserving resize, then
 * padding on both sides). */
struct Letterbox
{
	int inputWidth = 640, inputHeight = 640;
	int originalWidth = 0, originalHeight = 0;
	double scale = 1;  //!< original -> input
	int padX = 0, padY = 0;	 //!< input pixels left / top of the resized image

	/** The letterbox of an image of size (w, h) into (inW, inH), centred. */
	static Letterbox fit(int w, int h, int inW, int inH);
};

/** Letterboxed copy of `image` (padding value 114, as in training). */
cv::Mat applyLetterbox(const cv::Mat& image, const Letterbox& lb);

struct YoloSegOptions
{
	float confidenceThreshold = 0.25f;
	float nmsThreshold = 0.45f;	 //!< IoU above which the weaker box is suppressed
	float maskThreshold = 0.5f;	 //!< on the sigmoid of the mask logits
	bool classAgnosticNms = false;
	int maxDetections = 100;
	/** Model class index -> our class; indices without an entry (or nullopt) are ignored. */
	std::vector<std::optional<LandmarkClass>> classMap = {LandmarkClass::Pole, LandmarkClass::Trunk};
};

/** Decoded detections as masks in ORIGINAL image pixels (space = Colour). Throws spf::Error
 * for tensors of unexpected shapes. */
InstanceMaskSet decodeYoloSeg(const cv::Mat& output0, const cv::Mat& protos, const Letterbox& lb,
	const YoloSegOptions& opts);

/** "pole,trunk" -> {Pole, Trunk}; "-" or "none" or unknown-free: skip that model index. */
std::vector<std::optional<LandmarkClass>> parseYoloClassMap(const std::string& list);

}  // namespace spf::frontend
