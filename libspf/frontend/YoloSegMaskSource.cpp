#include "libspf/frontend/YoloSegMaskSource.h"

#include <opencv2/imgproc.hpp>

#include <filesystem>

#include "libspf/core/PathChecks.h"
#include "libspf/core/Error.h"

namespace spf::frontend
{
YoloSegMaskSource::YoloSegMaskSource(YoloSegSourceOptions opts) : m_opts(std::move(opts))
{
	if (!pathExists(m_opts.modelPath)) throw Error(m_opts.modelPath + ": segmentation model not found");
	if (m_opts.inputWidth <= 0 || m_opts.inputHeight <= 0 || m_opts.inputWidth % 32 || m_opts.inputHeight % 32)
		throw Error("YOLO model input size must be a positive multiple of 32");
	try
	{
		m_net = cv::dnn::readNetFromONNX(m_opts.modelPath);
	}
	catch (const cv::Exception& e)
	{
		throw Error(m_opts.modelPath + ": cannot load the ONNX model: " + e.what());
	}
	if (m_net.empty()) throw Error(m_opts.modelPath + ": cannot load the ONNX model");
	m_net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
	m_net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
}

InstanceMaskSet YoloSegMaskSource::run(const cv::Mat& bgr)
{
	if (bgr.empty() || bgr.type() != CV_8UC3) throw Error("YOLO model input must be an 8-bit BGR image");
	const Letterbox lb = Letterbox::fit(bgr.cols, bgr.rows, m_opts.inputWidth, m_opts.inputHeight);
	const cv::Mat input = applyLetterbox(bgr, lb);
	const cv::Mat blob = cv::dnn::blobFromImage(input, 1.0 / 255.0, cv::Size(), cv::Scalar(), m_opts.swapRB, false);
	m_net.setInput(blob);
	std::vector<cv::Mat> outs;
	try
	{
		m_net.forward(outs, m_net.getUnconnectedOutLayersNames());
	}
	catch (const cv::Exception& e)
	{
		throw Error(m_opts.modelPath + ": inference failed: " + e.what());
	}
	const cv::Mat* det = nullptr;
	const cv::Mat* protos = nullptr;
	for (const auto& o : outs)
	{
		if (o.dims == 3) det = &o;
		if (o.dims == 4) protos = &o;
	}
	if (!det || !protos)
		throw Error(m_opts.modelPath + ": not an instance-segmentation model (needs a [1,C,N] and a [1,nm,mh,mw] output)");
	return decodeYoloSeg(*det, *protos, lb, m_opts.decode);
}

InstanceMaskSet YoloSegMaskSource::masksFor(const MaskRequest& req)
{
	if (!req.colour.empty()) return run(req.colour);
	if (req.obs && req.obs->hasIntensityImage)
	{
		cv::Mat img = req.obs->intensityImage.asCvMat<cv::Mat>(mrpt::img::SHALLOW_COPY);
		if (img.channels() == 1) cv::cvtColor(img, img, cv::COLOR_GRAY2BGR);
		return run(img);
	}
	InstanceMaskSet none;
	none.space = MaskImageSpace::Colour;
	return none;
}
}  // namespace spf::frontend
