#include "libspf/frontend/CameraLandmarkProjector.h"

#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/math/TPoint2D.h>
#include <opencv2/core.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <ostream>

#include "libspf/core/Error.h"
#include "libspf/core/NumericRange.h"
#include "libspf/core/YamlSection.h"

namespace spf::frontend
{
std::optional<LandmarkClass> classFromLabelName(const std::string& name)
{
	std::string head;
	for (char ch : name)
	{
		if (!std::isalpha(static_cast<unsigned char>(ch))) break;
		head += ch;
	}
	const auto c = parseClassName(head);
	if (!c || *c == LandmarkClass::Background) return std::nullopt;
	return c;
}

void TCameraProjectorOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& c, const std::string& s)
{
	depthPercentile = readNumber(c, s, "depth_percentile", depthPercentile);
	minDepth = readNumber(c, s, "min_depth", minDepth);
	maxDepth = readNumber(c, s, "max_depth", maxDepth);
	minValidPixels = readInteger(c, s, "min_valid_pixels", minValidPixels);
	minScore = readNumber(c, s, "min_score", minScore);
	surfaceToCentre = readNumber(c, s, "surface_to_centre", surfaceToCentre);
	const std::string b = c.read_string(s, "bearing_pixel", "");
	if (b == "centroid") bearingPixel = BearingPixel::MaskCentroid;
	else if (b == "depth") bearingPixel = BearingPixel::DepthPixel;
	else if (!b.empty()) throw Error("[" + s + "] bearing_pixel must be centroid or depth (got '" + b + "')");
	validate();
}

void TCameraProjectorOptions::dumpToTextStream(std::ostream& o) const
{
	o << "depthPercentile=" << depthPercentile << " minDepth=" << minDepth << " maxDepth=" << maxDepth
	  << " minValidPixels=" << minValidPixels << " minScore=" << minScore
	  << " bearingPixel=" << (bearingPixel == BearingPixel::MaskCentroid ? "centroid" : "depth")
	  << " surfaceToCentre=" << surfaceToCentre << "\n";
}

void TCameraProjectorOptions::validate() const
{
	const OptionCheck require("camera projector");
	require(depthPercentile, NumericRange::rightOpen(0, 100), "depth_percentile must be in [0, 100) (0 = minimum)");
	require(minDepth >= 0 && maxDepth > minDepth, "need 0 <= min_depth < max_depth");
	require(minValidPixels >= 1, "min_valid_pixels must be >= 1");
	require(surfaceToCentre, NumericRange::atLeast(0), "surface_to_centre must be >= 0");
}

namespace
{
void requirePositiveIntrinsics(const mrpt::img::TCamera& cam, const char* which)
{
	if (!(cam.fx() > 0) || !(cam.fy() > 0) || cam.ncols == 0 || cam.nrows == 0)
		throw Error(std::string("camera projector: ") + which + " camera intrinsics are not set (fx, fy, size)");
}
}  // namespace

CameraFrame cameraFrameFrom(const mrpt::obs::CObservation3DRangeScan& obs)
{
	if (!obs.hasRangeImage) throw Error("camera observation '" + obs.sensorLabel + "' has no range image");
	const auto& R = obs.rangeImage;
	CameraFrame f;
	f.depthCamera = obs.cameraParams;
	f.colourCamera = obs.cameraParamsIntensity;
	f.colourWrtDepth = obs.relativePoseIntensityWRTDepth;
	f.depthOnRobot = obs.sensorPose;
	if (std::size_t(R.cols()) != f.depthCamera.ncols || std::size_t(R.rows()) != f.depthCamera.nrows)
		throw Error("camera observation '" + obs.sensorLabel + "': range image " + std::to_string(R.cols()) + "x" +
					std::to_string(R.rows()) + " but cameraParams say " + std::to_string(f.depthCamera.ncols) + "x" +
					std::to_string(f.depthCamera.nrows));
	requirePositiveIntrinsics(f.depthCamera, "depth");
	if (!(obs.rangeUnits > 0)) throw Error("camera observation '" + obs.sensorLabel + "': rangeUnits must be > 0");
	f.depth = cv::Mat1f(int(R.rows()), int(R.cols()), 0.f);
	const double fx = f.depthCamera.fx(), fy = f.depthCamera.fy(), cx = f.depthCamera.cx(), cy = f.depthCamera.cy();
	for (int r = 0; r < f.depth.rows; ++r)
		for (int c = 0; c < f.depth.cols; ++c)
		{
			const double v = double(R(r, c)) * obs.rangeUnits;
			if (v <= 0) continue;
			if (obs.range_is_depth) f.depth(r, c) = float(v);
			else
			{
				const double ky = (cx - c) / fx, kz = (cy - r) / fy;
				f.depth(r, c) = float(v / std::sqrt(1 + ky * ky + kz * kz));
			}
		}
	return f;
}

cv::Mat1f registerDepthToColour(const CameraFrame& f)
{
	requirePositiveIntrinsics(f.depthCamera, "depth");
	requirePositiveIntrinsics(f.colourCamera, "colour");
	const auto& D = f.depthCamera;
	const auto& C = f.colourCamera;
	cv::Mat1f out(int(C.nrows), int(C.ncols), 0.f);
	// A depth pixel covers about (colour f / depth f) colour pixels: splat that footprint so
	// that a higher-resolution colour image has no holes.
	const int half = std::max(0, int(std::ceil(0.5 * C.fx() / D.fx() - 0.5)));
	// Depth frame -> colour optical frame, as a plain rotation + translation (per-pixel hot loop).
	mrpt::math::CMatrixDouble44 H;
	f.colourWrtDepth.getInverseHomogeneousMatrix(H);
	for (int r = 0; r < f.depth.rows; ++r)
		for (int c = 0; c < f.depth.cols; ++c)
		{
			const double d = f.depth(r, c);
			if (!(d > 0)) continue;
			const double px = d, py = (D.cx() - c) * d / D.fx(), pz = (D.cy() - r) * d / D.fy();
			const double x = H(0, 0) * px + H(0, 1) * py + H(0, 2) * pz + H(0, 3);
			const double y = H(1, 0) * px + H(1, 1) * py + H(1, 2) * pz + H(1, 3);
			const double z = H(2, 0) * px + H(2, 1) * py + H(2, 2) * pz + H(2, 3);
			if (!(z > 0)) continue;
			const int u = int(std::lround(C.fx() * x / z + C.cx())), v = int(std::lround(C.fy() * y / z + C.cy()));
			for (int dv = -half; dv <= half; ++dv)
				for (int du = -half; du <= half; ++du)
				{
					const int uu = u + du, vv = v + dv;
					if (uu < 0 || vv < 0 || uu >= out.cols || vv >= out.rows) continue;
					float& o = out(vv, uu);
					if (o == 0.f || z < o) o = float(z);
				}
		}
	return out;
}

CameraLandmarkProjector::CameraLandmarkProjector(TCameraProjectorOptions opts) : m_opts(std::move(opts))
{
	m_opts.validate();
}

namespace
{
/** The image the masks are drawn on: the depth image, or the depth registered to the colour
 * image for colour-space masks, with that camera and its pose on the robot. */
struct MaskImage
{
	bool colour = false;
	cv::Mat1f registered;
	const cv::Mat1f* depth = nullptr;
	const mrpt::img::TCamera* cam = nullptr;
	mrpt::poses::CPose3D camOnRobot;

	MaskImage(const CameraFrame& frame, const InstanceMaskSet& set) : colour(set.space == MaskImageSpace::Colour)
	{
		if (colour && !set.masks.empty()) registered = registerDepthToColour(frame);
		else requirePositiveIntrinsics(frame.depthCamera, "depth");
		depth = colour ? &registered : &frame.depth;
		cam = colour ? &frame.colourCamera : &frame.depthCamera;
		camOnRobot = colour ? frame.depthOnRobot + frame.colourWrtDepth : frame.depthOnRobot;
	}
	MaskImage(const MaskImage&) = delete;  // `depth` may point at its own `registered`
	MaskImage& operator=(const MaskImage&) = delete;
};

struct DepthSample
{
	float d;
	int u, v;
};

/** The mask's pixels (within its bounds, if set) into `pix`. */
void maskPixels(const InstanceMask& m, std::vector<cv::Point>& pix)
{
	pix.clear();
	cv::Rect area(0, 0, m.mask.cols, m.mask.rows);
	if (!m.bounds.empty()) area &= m.bounds;
	const cv::Mat1b part = m.mask(area);
	if (cv::countNonZero(part) > 0) cv::findNonZero(part, pix);
	for (auto& p : pix) p += area.tl();
}

/** The pixels' depths within [minDepth, maxDepth] into `samples`; (su, sv) sums all pixels'
 * coordinates (for the mask's centroid). */
void depthSamples(const std::vector<cv::Point>& pix, const cv::Mat1f& depth, const TCameraProjectorOptions& o,
	std::vector<DepthSample>& samples, double& su, double& sv)
{
	samples.clear();
	su = 0, sv = 0;
	for (const auto& p : pix)
	{
		su += p.x, sv += p.y;
		const float d = depth(p.y, p.x);
		if (d >= o.minDepth && d <= o.maxDepth) samples.push_back({d, p.x, p.y});
	}
}

/** The statistic: minimum, or the p-th percentile (nearest rank); reorders `samples`. */
DepthSample selectDepth(std::vector<DepthSample>& samples, double percentile)
{
	std::size_t k = 0;
	if (percentile > 0) k = std::min(samples.size() - 1, std::size_t(std::floor(percentile / 100.0 * samples.size())));
	std::nth_element(samples.begin(), samples.begin() + long(k), samples.end(),
		[](const DepthSample& a, const DepthSample& b) { return a.d < b.d; });
	return samples[k];
}

/** Pixel (u, v) at depth d: a point in the camera's own frame (colour: optical, z forward;
 * depth: MRPT's, x forward), then on the robot, pushed surfaceToCentre further from the camera
 * (the mask sees the landmark's surface, the map holds its centre). */
mrpt::math::TPoint2D onRobot(const MaskImage& img, double u, double v, double d, double surfaceToCentre)
{
	const mrpt::img::TCamera& cam = *img.cam;
	double px, py, pz;
	if (img.colour)
	{
		const double xo = (u - cam.cx()) * d / cam.fx(), yo = (v - cam.cy()) * d / cam.fy();
		img.camOnRobot.composePoint(xo, yo, d, px, py, pz);
	}
	else
		img.camOnRobot.composePoint(d, (cam.cx() - u) * d / cam.fx(), (cam.cy() - v) * d / cam.fy(), px, py, pz);
	if (surfaceToCentre > 0)
	{
		const double ox = img.camOnRobot.x(), oy = img.camOnRobot.y();
		const double n = std::hypot(px - ox, py - oy);
		if (n > 1e-9)
		{
			px += surfaceToCentre * (px - ox) / n;
			py += surfaceToCentre * (py - oy) / n;
		}
	}
	return {px, py};
}
}  // namespace

std::vector<BevLandmark> CameraLandmarkProjector::project(
	const CameraFrame& frame, const InstanceMaskSet& set, CameraProjectionStats* statsOut) const
{
	CameraProjectionStats stats;
	std::vector<BevLandmark> out;
	const MaskImage img(frame, set);
	const cv::Mat1f& depth = *img.depth;
	std::vector<DepthSample> samples;
	std::vector<cv::Point> pix;
	for (const auto& m : set.masks)
	{
		++stats.masks;
		if (m.mask.rows != depth.rows || m.mask.cols != depth.cols)
			throw Error("instance mask " + std::to_string(m.id) + " is " + std::to_string(m.mask.cols) + "x" +
						std::to_string(m.mask.rows) + " but the " + (img.colour ? "colour" : "depth") + " image is " +
						std::to_string(depth.cols) + "x" + std::to_string(depth.rows));
		if (m.score < m_opts.minScore)
		{
			++stats.lowScore;
			continue;
		}
		maskPixels(m, pix);
		double su = 0, sv = 0;
		depthSamples(pix, depth, m_opts, samples, su, sv);
		if (int(samples.size()) < m_opts.minValidPixels)
		{
			++stats.tooFewDepthPixels;
			continue;
		}
		const DepthSample sel = selectDepth(samples, m_opts.depthPercentile);
		const bool centroid = m_opts.bearingPixel == BearingPixel::MaskCentroid;
		const double u = centroid ? su / pix.size() : sel.u, v = centroid ? sv / pix.size() : sel.v;
		const mrpt::math::TPoint2D p = onRobot(img, u, v, sel.d, m_opts.surfaceToCentre);
		BevLandmark lm;
		lm.x = p.x;
		lm.y = p.y;
		lm.cls = m.cls;
		lm.score = m.score;
		lm.numPoints = int(samples.size());
		out.push_back(lm);
		++stats.projected;
	}
	if (statsOut) *statsOut = stats;
	return out;
}
}  // namespace spf::frontend
