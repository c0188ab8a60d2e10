#include "libspf/sim/CameraSim.h"

#include <mrpt/obs/TPixelLabelInfo.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <climits>

#include "libspf/core/Error.h"

namespace spf::sim
{
namespace
{
std::vector<Circle> allCircles(const World& w)
{
	std::vector<Circle> out;
	for (std::size_t i = 0; i < w.cylinders.size(); ++i)
		out.push_back({w.cylinders[i].x, w.cylinders[i].y, w.cylinders[i].r, static_cast<int>(i)});
	return out;
}

double minDepthUnder(const cv::Mat& depth, const cv::Rect& box, const cv::Mat& mask)
{
	int best = 0;
	for (int r = 0; r < box.height; ++r)
	{
		const auto* m = mask.ptr<std::uint8_t>(r);
		const auto* d = depth.ptr<std::uint16_t>(box.y + r) + box.x;
		for (int c = 0; c < box.width; ++c)
			if (m[c] && d[c] > 0 && (best == 0 || d[c] < best)) best = d[c];
	}
	return best * 0.001;
}
}  // namespace

CameraSim::CameraSim(const World& world, const CameraParams& p) : m_world(world), m_p(p), m_caster(allCircles(world))
{
	if (p.width < 1 || p.height < 1 || !(p.fx > 0) || !(p.fy > 0)) throw Error("camera: invalid intrinsics");
	if (p.every < 1) throw Error("camera: 'every' must be at least 1");
	if (!(p.maxDepth > p.minDepth && p.minDepth >= 0) || p.maxDepth > 65.0)
		throw Error("camera: need 0 <= min_depth < max_depth <= 65 m (16-bit millimetres)");
	if (p.maxInstances < 1 || p.maxInstances > kMaxMaskInstances)
		throw Error("camera: max_instances must be in [1, " + std::to_string(kMaxMaskInstances) + "]");
	m_config.name = "simulated";
	m_config.depth = CameraIntrinsics{p.width, p.height, p.fx, p.fy, p.cx, p.cy, {0, 0, 0, 0, 0}};
	const double mount[6] = {p.x, p.y, p.z, p.yawDeg, 0, 0};
	std::copy(mount, mount + 6, m_config.sensorPose);
	m_config.maxDepth = p.maxDepth;
	for (double v : {p.missTrunk, p.missPole, p.confusion})
		if (v < 0 || v > 1) throw Error("camera: detection probabilities must be in [0, 1]");
	if (p.falsePositives < 0 || p.maskMorphPx < 0 || p.depthNoiseAt1m < 0)
		throw Error("camera: false_positives, mask_morph_px and depth_noise must be non-negative");
}

CameraFrame CameraSim::renderTruth(const TruthSample& pose, std::mt19937_64& rng) const
{
	CameraFrame f;
	f.depth = cv::Mat::zeros(m_p.height, m_p.width, CV_16U);
	f.cylinderIds = cv::Mat::zeros(m_p.height, m_p.width, CV_32S);
	const double cyaw = std::cos(pose.yaw), syaw = std::sin(pose.yaw);
	const double camX = pose.x + cyaw * m_p.x - syaw * m_p.y;
	const double camY = pose.y + syaw * m_p.x + cyaw * m_p.y;
	const double heading = pose.yaw + m_p.yawDeg * M_PI / 180.0;
	const double ch = std::cos(heading), sh = std::sin(heading);
	std::normal_distribution<double> n01(0.0, 1.0);
	std::vector<CircleHit> hits;
	std::vector<char> filled(m_p.height);
	// The ground's depth depends on the image row only.
	std::vector<std::uint16_t> groundMm(m_p.height, 0);
	if (m_p.ground)
		for (int v = 0; v < m_p.height; ++v)
			if (v > m_p.cy)
			{
				const double depth = m_p.z * m_p.fy / (v - m_p.cy);
				if (depth >= m_p.minDepth && depth <= m_p.maxDepth)
					groundMm[v] = static_cast<std::uint16_t>(std::lround(depth * 1000.0));
			}
	for (int u = 0; u < m_p.width; ++u)
	{
		// Column u is the vertical plane through the direction (1, a) of the sensor frame.
		const double a = (m_p.cx - u) / m_p.fx;
		const double norm = std::sqrt(1.0 + a * a);
		const double dx = (ch - sh * a) / norm, dy = (sh + ch * a) / norm;
		m_caster.castAll(camX, camY, dx, dy, m_p.maxDepth * norm, hits);
		std::fill(filled.begin(), filled.end(), 0);
		for (const auto& h : hits)
		{
			const Cylinder& c = m_world.cylinders[h.id];
			double depth = h.range / norm;
			// Rows whose ray height at this depth is within the cylinder's extent.
			const double vTop = m_p.cy - (c.z1 - m_p.z) * m_p.fy / depth;
			const double vBot = m_p.cy - (c.z0 - m_p.z) * m_p.fy / depth;
			const int v0 = std::max(0, static_cast<int>(std::ceil(vTop)));
			const int v1 = std::min(m_p.height - 1, static_cast<int>(std::floor(vBot)));
			if (v0 > v1) continue;
			if (m_p.depthNoiseAt1m > 0) depth += m_p.depthNoiseAt1m * depth * depth * n01(rng);
			const bool measurable = depth >= m_p.minDepth && depth <= m_p.maxDepth;
			const auto mm = static_cast<std::uint16_t>(std::lround(depth * 1000.0));
			for (int v = v0; v <= v1; ++v)
			{
				if (filled[v]) continue;
				filled[v] = 1;
				f.cylinderIds.at<std::int32_t>(v, u) = h.id + 1;
				if (measurable) f.depth.at<std::uint16_t>(v, u) = mm;
			}
		}
		if (m_p.ground)
			for (int v = 0; v < m_p.height; ++v)
				if (!filled[v] && groundMm[v]) f.depth.at<std::uint16_t>(v, u) = groundMm[v];
	}
	f.detections = trueInstances(f);
	f.visibleInstances = static_cast<int>(f.detections.size());
	return f;
}

std::vector<Detection> CameraSim::trueInstances(const CameraFrame& f) const
{
	// Bounding boxes and pixel counts of every visible landmark cylinder.
	const std::size_t n = m_world.cylinders.size();
	std::vector<int> u0(n, INT32_MAX), v0(n, INT32_MAX), u1(n, -1), v1(n, -1), counts(n, 0);
	for (int v = 0; v < f.cylinderIds.rows; ++v)
	{
		const auto* row = f.cylinderIds.ptr<std::int32_t>(v);
		for (int u = 0; u < f.cylinderIds.cols; ++u)
		{
			const int id = row[u] - 1;
			if (id < 0) continue;
			u0[id] = std::min(u0[id], u), u1[id] = std::max(u1[id], u);
			v0[id] = std::min(v0[id], v), v1[id] = std::max(v1[id], v);
			++counts[id];
		}
	}
	std::vector<std::pair<int, cv::Rect>> boxes;
	for (std::size_t id = 0; id < n; ++id)
		if (counts[id] > 0 && m_world.cylinders[id].landmark >= 0)
			boxes.emplace_back(static_cast<int>(id), cv::Rect(u0[id], v0[id], u1[id] - u0[id] + 1, v1[id] - v0[id] + 1));
	std::vector<Detection> out;
	for (const auto& [id, box] : boxes)
	{
		if (counts[id] < m_p.minInstancePixels) continue;
		Detection d;
		d.landmark = m_world.cylinders[id].landmark;
		d.trueCls = m_world.site.landmarks[d.landmark].cls;
		d.cls = d.trueCls;
		d.box = box;
		d.mask = (f.cylinderIds(box) == id + 1);
		d.minDepth = minDepthUnder(f.depth, box, d.mask);
		out.push_back(std::move(d));
	}
	return out;
}

void CameraSim::applyDetectorErrors(CameraFrame& f, std::mt19937_64& rng) const
{
	std::uniform_real_distribution<double> u01(0.0, 1.0);
	const cv::Rect image(0, 0, m_p.width, m_p.height);
	std::vector<Detection> kept;
	for (auto& d : f.detections)
	{
		const double miss = u01(rng), confuse = u01(rng), morph = u01(rng);
		if (miss < (d.trueCls == LandmarkClass::Pole ? m_p.missPole : m_p.missTrunk)) continue;
		if (confuse < m_p.confusion) d.cls = (d.cls == LandmarkClass::Pole) ? LandmarkClass::Trunk : LandmarkClass::Pole;
		const int k = static_cast<int>(std::floor(morph * (2 * m_p.maskMorphPx + 1))) - m_p.maskMorphPx;
		if (k != 0)
		{
			const int pad = std::abs(k);
			const cv::Rect grown = cv::Rect(d.box.x - pad, d.box.y - pad, d.box.width + 2 * pad, d.box.height + 2 * pad) & image;
			cv::Mat m = cv::Mat::zeros(grown.size(), CV_8U);
			d.mask.copyTo(m(cv::Rect(d.box.x - grown.x, d.box.y - grown.y, d.box.width, d.box.height)));
			const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * pad + 1, 2 * pad + 1));
			if (k > 0) cv::dilate(m, m, kernel);
			else
				cv::erode(m, m, kernel);
			const cv::Rect nz = cv::boundingRect(m);
			if (nz.area() == 0) continue;  // eroded away
			d.box = cv::Rect(grown.x + nz.x, grown.y + nz.y, nz.width, nz.height);
			d.mask = m(nz).clone();
		}
		d.minDepth = minDepthUnder(f.depth, d.box, d.mask);
		kept.push_back(std::move(d));
	}
	// False positives: a visible unmapped object (weed, foliage, headland object) taken for a
	// landmark, or else a random vertical blob.
	const int nFalse = m_p.falsePositives > 0 ? std::poisson_distribution<int>(m_p.falsePositives)(rng) : 0;
	if (nFalse > 0)
	{
		std::vector<int> clutter;
		{
			std::vector<char> seen(m_world.cylinders.size(), 0);
			for (int v = 0; v < f.cylinderIds.rows; v += 4)
				for (int u = 0; u < f.cylinderIds.cols; u += 2)
				{
					const int id = f.cylinderIds.at<std::int32_t>(v, u) - 1;
					if (id >= 0 && m_world.cylinders[id].landmark < 0 && !seen[id]) seen[id] = 1, clutter.push_back(id);
				}
			std::sort(clutter.begin(), clutter.end());
		}
		for (int k = 0; k < nFalse; ++k)
		{
			Detection d;
			d.cls = u01(rng) < 0.5 ? LandmarkClass::Trunk : LandmarkClass::Pole;
			const double pick = u01(rng), bw = u01(rng), bh = u01(rng), bu = u01(rng), bv = u01(rng);
			if (!clutter.empty())
			{
				const int id = clutter[std::min<std::size_t>(clutter.size() - 1, static_cast<std::size_t>(pick * clutter.size()))];
				const cv::Mat full = (f.cylinderIds == id + 1);
				d.box = cv::boundingRect(full);
				d.mask = full(d.box).clone();
			}
			else
			{
				const int w = 4 + static_cast<int>(bw * 24), h = 20 + static_cast<int>(bh * 120);
				d.box = cv::Rect(static_cast<int>(bu * (m_p.width - w)), static_cast<int>(bv * (m_p.height - h)), w, h) & image;
				d.mask = cv::Mat(d.box.size(), CV_8U, cv::Scalar(255));
			}
			if (d.box.area() == 0) continue;
			d.minDepth = minDepthUnder(f.depth, d.box, d.mask);
			kept.push_back(std::move(d));
		}
	}
	f.detections = std::move(kept);
}

CameraFrame CameraSim::render(const TruthSample& pose, std::mt19937_64& rng) const
{
	CameraFrame f = renderTruth(pose, rng);
	applyDetectorErrors(f, rng);
	// Nearest first (no valid depth last), capped: the pixel-label field has limited bits.
	std::stable_sort(f.detections.begin(), f.detections.end(), [](const Detection& a, const Detection& b) {
		const double da = a.minDepth > 0 ? a.minDepth : 1e9, db = b.minDepth > 0 ? b.minDepth : 1e9;
		return da < db;
	});
	if (static_cast<int>(f.detections.size()) > m_p.maxInstances) f.detections.resize(m_p.maxInstances);
	return f;
}

InstanceMask CameraSim::instanceMask(const CameraFrame& f) const
{
	InstanceMask m;
	m.ids = cv::Mat::zeros(m_p.height, m_p.width, CV_16U);
	for (std::size_t k = f.detections.size(); k-- > 0;)	 // farthest first: nearer ones overwrite
	{
		const Detection& d = f.detections[k];
		m.ids(d.box).setTo(static_cast<int>(k + 1), d.mask);
	}
	// Only instances that kept at least one pixel are listed (as the importer reads masks).
	std::vector<char> present(f.detections.size() + 1, 0);
	for (int r = 0; r < m.ids.rows; ++r)
	{
		const auto* row = m.ids.ptr<std::uint16_t>(r);
		for (int c = 0; c < m.ids.cols; ++c) present[row[c]] = 1;
	}
	for (std::size_t k = 0; k < f.detections.size(); ++k)
		if (present[k + 1]) m.classOf[static_cast<int>(k + 1)] = std::string(className(f.detections[k].cls));
	return m;
}

mrpt::obs::CObservation3DRangeScan::Ptr CameraSim::toObservation(const CameraFrame& f, mrpt::Clock::time_point t) const
{
	const InstanceMask mask = instanceMask(f);
	return makeRgbdObservation(f.depth, cv::Mat(), &mask, m_config, t);
}
}  // namespace spf::sim
