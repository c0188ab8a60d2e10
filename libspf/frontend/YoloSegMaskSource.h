#pragma once
// Instance masks from an ONNX YOLO segmentation model run with OpenCV's DNN module (CPU).
// The model is given by path at run time; none is shipped. The colour image is the
// request's `colour`, else the observation's intensityImage; frames without either have no
// masks.

#include <opencv2/dnn.hpp>

#include "libspf/frontend/InstanceMask.h"
#include "libspf/frontend/YoloSegDecoder.h"

namespace spf::frontend
{
struct YoloSegSourceOptions
{
	std::string modelPath;
	int inputWidth = 640, inputHeight = 640;
	bool swapRB = true;	 //!< images are BGR, the models expect RGB
	YoloSegOptions decode;
};

class YoloSegMaskSource : public IMaskSource
{
   public:
	/** Loads the network; throws spf::Error if the file is missing or not a loadable ONNX model. */
	explicit YoloSegMaskSource(YoloSegSourceOptions opts);
	InstanceMaskSet masksFor(const MaskRequest& request) override;
	std::string describe() const override { return "YOLO segmentation model " + m_opts.modelPath; }

	/** Runs the model on one BGR image. */
	InstanceMaskSet run(const cv::Mat& bgr);

   private:
	YoloSegSourceOptions m_opts;
	cv::dnn::Net m_net;
};

}  // namespace spf::frontend
