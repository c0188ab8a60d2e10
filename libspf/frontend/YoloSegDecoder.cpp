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

namespace
{
/** The two output tensors, shapes checked: channels-first [1, C, N] is the export's layout;
 * [1, N, C] is accepted too (C is the small one). */
struct YoloTensors
{
	const cv::Mat& protos;
	int nm = 0, mh = 0, mw = 0;	 //!< mask coefficients, prototype height and width
	bool channelsFirst = true;
	int C = 0, N = 0, nc = 0;  //!< channels, candidates, classes
	const float* base = nullptr;

	YoloTensors(const cv::Mat& out0, const cv::Mat& p) : protos(p)
	{
		if (protos.dims != 4 || protos.size[0] != 1)
			throw Error("YOLO decoding: mask prototypes must be a [1, nm, mh, mw] tensor");
		nm = protos.size[1], mh = protos.size[2], mw = protos.size[3];
		if (out0.dims != 3 || out0.size[0] != 1) throw Error("YOLO decoding: detections must be a [1, C, N] tensor");
		if (protos.type() != CV_32F || out0.type() != CV_32F) throw Error("YOLO decoding: tensors must be float32");
		channelsFirst = out0.size[1] <= out0.size[2];
		C = channelsFirst ? out0.size[1] : out0.size[2];
		N = channelsFirst ? out0.size[2] : out0.size[1];
		nc = C - 4 - nm;
		if (nc < 1)
			throw Error("YOLO decoding: " + std::to_string(C) + " channels cannot hold 4 box values, classes and " +
						std::to_string(nm) + " mask coefficients");
		base = out0.ptr<float>();
	}
	/** Channel ch of candidate i. */
	float at(int ch, int i) const { return channelsFirst ? base[std::size_t(ch) * N + i] : base[std::size_t(i) * C + ch]; }
};

/** Candidates above the confidence threshold whose best class is mapped: box (input pixels),
 * score, model class and candidate index. */
struct Candidates
{
	std::vector<cv::Rect2d> boxes;
	std::vector<float> scores;
	std::vector<int> classes, index;
};

Candidates selectCandidates(const YoloTensors& t, const YoloSegOptions& o)
{
	Candidates c;
	for (int i = 0; i < t.N; ++i)
	{
		int best = 0;
		float bs = t.at(4, i);
		for (int k = 1; k < t.nc; ++k)
			if (t.at(4 + k, i) > bs) bs = t.at(4 + k, i), best = k;
		if (!(bs >= o.confidenceThreshold)) continue;
		if (best >= int(o.classMap.size()) || !o.classMap[std::size_t(best)]) continue;
		const double cx = t.at(0, i), cy = t.at(1, i), w = t.at(2, i), h = t.at(3, i);
		c.boxes.emplace_back(cx - w / 2, cy - h / 2, w, h);
		c.scores.push_back(bs);
		c.classes.push_back(best);
		c.index.push_back(i);
	}
	return c;
}

/** NMS, per class unless agnostic (classes shifted apart so that they never overlap): the
 * positions in `c` of the candidates kept. */
std::vector<int> suppressOverlaps(const Candidates& c, const YoloSegOptions& o)
{
	std::vector<cv::Rect2d> nmsBoxes = c.boxes;
	if (!o.classAgnosticNms)
		for (std::size_t k = 0; k < nmsBoxes.size(); ++k) nmsBoxes[k].x += c.classes[k] * 8192.0;
	std::vector<int> keep;
	cv::dnn::NMSBoxes(nmsBoxes, c.scores, o.confidenceThreshold, o.nmsThreshold, keep, 1.f, o.maxDetections);
	return keep;
}

/** Original pixel (x, y) -> prototype pixel (ax x + bx, ay y + by): through the letterbox, then
 * the input->proto scale. */
struct ToPrototype
{
	double ax, bx, ay, by;
};
ToPrototype toPrototype(const Letterbox& lb, int mw, int mh)
{
	const double sx = double(mw) / lb.inputWidth, sy = double(mh) / lb.inputHeight;
	return {lb.scale * sx, (lb.padX + 0.5 * lb.scale) * sx - 0.5, lb.scale * sy, (lb.padY + 0.5 * lb.scale) * sy - 0.5};
}

/** The mask of candidate i inside its box b (input pixels), in original pixels: false when the
 * box is outside the image or no pixel passes the threshold. */
bool boxMask(const YoloTensors& t, int i, const cv::Rect2d& b, const Letterbox& lb, const ToPrototype& p,
	float maskThreshold, InstanceMask& m)
{
	// Crop to the box, in original pixels.
	const int x0 = std::max(0, int(std::floor((b.x - lb.padX) / lb.scale)));
	const int y0 = std::max(0, int(std::floor((b.y - lb.padY) / lb.scale)));
	const int x1 = std::min(lb.originalWidth, int(std::ceil((b.x + b.width - lb.padX) / lb.scale)));
	const int y1 = std::min(lb.originalHeight, int(std::ceil((b.y + b.height - lb.padY) / lb.scale)));
	m.mask = cv::Mat1b(lb.originalHeight, lb.originalWidth, uchar(0));
	if (!(x1 > x0 && y1 > y0)) return false;
	// Prototype pixels the box's pixels interpolate from (1 px margin): only those are
	// combined (coefficients . prototypes) and passed through the sigmoid.
	const int px0 = std::clamp(int(std::floor(p.ax * x0 + p.bx)) - 1, 0, t.mw - 1);
	const int py0 = std::clamp(int(std::floor(p.ay * y0 + p.by)) - 1, 0, t.mh - 1);
	const int px1 = std::clamp(int(std::ceil(p.ax * x1 + p.bx)) + 1, px0 + 1, t.mw);
	const int py1 = std::clamp(int(std::ceil(p.ay * y1 + p.by)) + 1, py0 + 1, t.mh);
	const cv::Rect proi(px0, py0, px1 - px0, py1 - py0);
	cv::Mat1f logits(proi.size(), 0.f);
	for (int j = 0; j < t.nm; ++j)
	{
		const cv::Mat plane(t.mh, t.mw, CV_32F, const_cast<float*>(t.protos.ptr<float>()) + std::size_t(j) * t.mh * t.mw);
		cv::scaleAdd(plane(proi), t.at(4 + t.nc + j, i), logits, logits);
	}
	cv::Mat prob;
	cv::exp(-logits, prob);
	prob = 1.0 / (1.0 + prob);
	// ROI pixel (x', y') = original (x0 + x', y0 + y') -> prototype ROI coordinates.
	const cv::Rect roi(x0, y0, x1 - x0, y1 - y0);
	const cv::Mat M = (cv::Mat_<double>(2, 3) << p.ax, 0, p.bx + p.ax * x0 - px0, 0, p.ay, p.by + p.ay * y0 - py0);
	cv::Mat part;
	cv::warpAffine(prob, part, M, roi.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
	cv::Mat1b bin = part > maskThreshold;
	if (cv::countNonZero(bin) == 0) return false;
	bin.copyTo(m.mask(roi));
	m.bounds = roi;
	return true;
}
}  // namespace

InstanceMaskSet decodeYoloSeg(const cv::Mat& out0, const cv::Mat& protos, const Letterbox& lb, const YoloSegOptions& o)
{
	const YoloTensors t(out0, protos);
	const Candidates c = selectCandidates(t, o);
	const ToPrototype p = toPrototype(lb, t.mw, t.mh);
	InstanceMaskSet set;
	set.space = MaskImageSpace::Colour;
	for (int k : suppressOverlaps(c, o))
	{
		const int i = c.index[std::size_t(k)];
		InstanceMask m;
		if (!boxMask(t, i, c.boxes[std::size_t(k)], lb, p, o.maskThreshold, m)) continue;
		m.cls = *o.classMap[std::size_t(c.classes[std::size_t(k)])];
		m.score = c.scores[std::size_t(k)];
		m.id = i;
		set.masks.push_back(std::move(m));
	}
	return set;
}
}  // namespace spf::frontend
