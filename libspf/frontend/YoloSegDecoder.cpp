#include "libspf/frontend/YoloSegDecoder.h"

#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "libspf/core/Error.h"

namespace spf::frontend
{
Letterbox Letterbox::fit(int w, int h, int inW, int inH)
{
	if (w <= 0 || h <= 0 || inW <= 0 || inH <= 0) throw Error("letterbox: image and input sizes must be positive");
	Letterbox lb;
	lb.inputWidth = inW;
	lb.inputHeight = inH;
	lb.originalWidth = w;
	lb.originalHeight = h;
	lb.scale = std::min(double(inW) / w, double(inH) / h);
	const int nw = int(std::lround(w * lb.scale)), nh = int(std::lround(h * lb.scale));
	lb.padX = (inW - nw) / 2;
	lb.padY = (inH - nh) / 2;
	return lb;
}

cv::Mat applyLetterbox(const cv::Mat& image, const Letterbox& lb)
{
	const int nw = int(std::lround(lb.originalWidth * lb.scale)), nh = int(std::lround(lb.originalHeight * lb.scale));
	cv::Mat resized;
	cv::resize(image, resized, cv::Size(nw, nh), 0, 0, cv::INTER_LINEAR);
	cv::Mat out(lb.inputHeight, lb.inputWidth, image.type(), cv::Scalar::all(114));
	resized.copyTo(out(cv::Rect(lb.padX, lb.padY, nw, nh)));
	return out;
}

std::vector<std::optional<LandmarkClass>> parseYoloClassMap(const std::string& list)
{
	std::vector<std::optional<LandmarkClass>> out;
	std::stringstream ss(list);
	for (std::string item; std::getline(ss, item, ',');)
	{
		item.erase(0, item.find_first_not_of(' '));
		item.erase(item.find_last_not_of(' ') + 1);
		if (item == "-" || item == "none" || item.empty())
		{
			out.emplace_back();
			continue;
		}
		const auto c = parseClassName(item);
		if (!c || *c == LandmarkClass::Background)
			throw Error("YOLO class map: '" + item + "' is not trunk, pole or '-' (ignored class)");
		out.emplace_back(*c);
	}
	if (out.empty()) throw Error("YOLO class map is empty");
	return out;
}

InstanceMaskSet decodeYoloSeg(const cv::Mat& out0, const cv::Mat& protos, const Letterbox& lb, const YoloSegOptions& o)
{
	if (protos.dims != 4 || protos.size[0] != 1)
		throw Error("YOLO decoding: mask prototypes must be a [1, nm, mh, mw] tensor");
	const int nm = protos.size[1], mh = protos.size[2], mw = protos.size[3];
	if (out0.dims != 3 || out0.size[0] != 1) throw Error("YOLO decoding: detections must be a [1, C, N] tensor");
	if (protos.type() != CV_32F || out0.type() != CV_32F) throw Error("YOLO decoding: tensors must be float32");
	// Channels-first [1, C, N] is the export's layout; accept [1, N, C] too (C is the small one).
	const bool channelsFirst = out0.size[1] <= out0.size[2];
	const int C = channelsFirst ? out0.size[1] : out0.size[2];
	const int N = channelsFirst ? out0.size[2] : out0.size[1];
	const int nc = C - 4 - nm;
	if (nc < 1)
		throw Error("YOLO decoding: " + std::to_string(C) + " channels cannot hold 4 box values, classes and " +
					std::to_string(nm) + " mask coefficients");
	const float* base = out0.ptr<float>();
	auto at = [&](int ch, int i) { return channelsFirst ? base[std::size_t(ch) * N + i] : base[std::size_t(i) * C + ch]; };

	std::vector<cv::Rect2d> boxes;
	std::vector<float> scores;
	std::vector<int> classes, cand;
	for (int i = 0; i < N; ++i)
	{
		int best = 0;
		float bs = at(4, i);
		for (int k = 1; k < nc; ++k)
			if (at(4 + k, i) > bs) bs = at(4 + k, i), best = k;
		if (!(bs >= o.confidenceThreshold)) continue;
		if (best >= int(o.classMap.size()) || !o.classMap[std::size_t(best)]) continue;
		const double cx = at(0, i), cy = at(1, i), w = at(2, i), h = at(3, i);
		boxes.emplace_back(cx - w / 2, cy - h / 2, w, h);
		scores.push_back(bs);
		classes.push_back(best);
		cand.push_back(i);
	}
	// NMS, per class unless agnostic (classes shifted apart so that they never overlap).
	std::vector<cv::Rect2d> nmsBoxes = boxes;
	if (!o.classAgnosticNms)
		for (std::size_t k = 0; k < nmsBoxes.size(); ++k) nmsBoxes[k].x += classes[k] * 8192.0;
	std::vector<int> keep;
	cv::dnn::NMSBoxes(nmsBoxes, scores, o.confidenceThreshold, o.nmsThreshold, keep, 1.f, o.maxDetections);

	InstanceMaskSet set;
	set.space = MaskImageSpace::Colour;
	// Original pixel (x, y) -> prototype pixel: through the letterbox, then the input->proto scale.
	const double sx = double(mw) / lb.inputWidth, sy = double(mh) / lb.inputHeight;
	const double ax = lb.scale * sx, bx = (lb.padX + 0.5 * lb.scale) * sx - 0.5;
	const double ay = lb.scale * sy, by = (lb.padY + 0.5 * lb.scale) * sy - 0.5;
	for (int k : keep)
	{
		const int i = cand[std::size_t(k)];
		// Crop to the box, in original pixels.
		const cv::Rect2d& b = boxes[std::size_t(k)];
		const int x0 = std::max(0, int(std::floor((b.x - lb.padX) / lb.scale)));
		const int y0 = std::max(0, int(std::floor((b.y - lb.padY) / lb.scale)));
		const int x1 = std::min(lb.originalWidth, int(std::ceil((b.x + b.width - lb.padX) / lb.scale)));
		const int y1 = std::min(lb.originalHeight, int(std::ceil((b.y + b.height - lb.padY) / lb.scale)));
		InstanceMask m;
		m.mask = cv::Mat1b(lb.originalHeight, lb.originalWidth, uchar(0));
		if (x1 > x0 && y1 > y0)
		{
			// Prototype pixels the box's pixels interpolate from (1 px margin): only those are
			// combined (coefficients . prototypes) and passed through the sigmoid.
			const int px0 = std::clamp(int(std::floor(ax * x0 + bx)) - 1, 0, mw - 1);
			const int py0 = std::clamp(int(std::floor(ay * y0 + by)) - 1, 0, mh - 1);
			const int px1 = std::clamp(int(std::ceil(ax * x1 + bx)) + 1, px0 + 1, mw);
			const int py1 = std::clamp(int(std::ceil(ay * y1 + by)) + 1, py0 + 1, mh);
			const cv::Rect proi(px0, py0, px1 - px0, py1 - py0);
			cv::Mat1f logits(proi.size(), 0.f);
			for (int j = 0; j < nm; ++j)
			{
				const cv::Mat plane(mh, mw, CV_32F, const_cast<float*>(protos.ptr<float>()) + std::size_t(j) * mh * mw);
				cv::scaleAdd(plane(proi), at(4 + nc + j, i), logits, logits);
			}
			cv::Mat prob;
			cv::exp(-logits, prob);
			prob = 1.0 / (1.0 + prob);
			// ROI pixel (x', y') = original (x0 + x', y0 + y') -> prototype ROI coordinates.
			const cv::Rect roi(x0, y0, x1 - x0, y1 - y0);
			const cv::Mat M = (cv::Mat_<double>(2, 3) << ax, 0, bx + ax * x0 - px0, 0, ay, by + ay * y0 - py0);
			cv::Mat part;
			cv::warpAffine(prob, part, M, roi.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
			cv::Mat1b bin = part > o.maskThreshold;
			if (cv::countNonZero(bin) == 0) continue;
			bin.copyTo(m.mask(roi));
			m.bounds = roi;
		}
		else
			continue;
		m.cls = *o.classMap[std::size_t(classes[std::size_t(k)])];
		m.score = scores[std::size_t(k)];
		m.id = i;
		set.masks.push_back(std::move(m));
	}
	return set;
}
}  // namespace spf::frontend
