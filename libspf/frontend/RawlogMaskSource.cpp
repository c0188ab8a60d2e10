#include "libspf/frontend/RawlogMaskSource.h"

#include <mrpt/obs/TPixelLabelInfo.h>

#include "libspf/core/Error.h"

namespace spf::frontend
{
namespace
{
// Bitfield of pixel (r, c) whatever the label storage width.
struct LabelBits
{
	int rows = 0, cols = 0;
	std::vector<std::uint64_t> v;
	std::uint64_t operator()(int r, int c) const { return v[std::size_t(r) * cols + c]; }
};

template <unsigned N>
bool readLabels(const mrpt::obs::TPixelLabelInfoBase& base, LabelBits& out)
{
	const auto* p = dynamic_cast<const mrpt::obs::TPixelLabelInfo<N>*>(&base);
	if (!p) return false;
	const auto& M = p->pixelLabels;
	out.rows = int(M.rows());
	out.cols = int(M.cols());
	out.v.resize(std::size_t(out.rows) * out.cols);
	for (int r = 0; r < out.rows; ++r)
		for (int c = 0; c < out.cols; ++c) out.v[std::size_t(r) * out.cols + c] = std::uint64_t(M(r, c));
	return true;
}
}  // namespace

InstanceMaskSet masksFromPixelLabels(const mrpt::obs::CObservation3DRangeScan& obs, std::optional<MaskImageSpace> space)
{
	InstanceMaskSet set;
	if (!obs.hasPixelLabels()) return set;
	const auto& info = *obs.pixelLabels;
	LabelBits bits;
	if (!readLabels<1>(info, bits) && !readLabels<2>(info, bits) && !readLabels<4>(info, bits) &&
		!readLabels<8>(info, bits))
		throw Error("camera observation '" + obs.sensorLabel + "': unsupported pixel label storage");
	const bool matchesDepth = obs.hasRangeImage && bits.rows == int(obs.rangeImage.rows()) &&
							  bits.cols == int(obs.rangeImage.cols());
	const bool matchesColour =
		bits.rows == int(obs.cameraParamsIntensity.nrows) && bits.cols == int(obs.cameraParamsIntensity.ncols);
	if (space) set.space = *space;
	else if (matchesDepth) set.space = MaskImageSpace::Depth;
	else if (matchesColour) set.space = MaskImageSpace::Colour;
	else
		throw Error("camera observation '" + obs.sensorLabel + "': pixel labels are " + std::to_string(bits.cols) + "x" +
					std::to_string(bits.rows) + ", matching neither the range image nor the colour camera");
	for (const auto& [idx, name] : info.pixelLabelNames)
	{
		const auto cls = classFromLabelName(name);
		if (!cls || idx >= 64) continue;
		InstanceMask m;
		m.cls = *cls;
		m.id = idx;
		m.mask = cv::Mat1b(bits.rows, bits.cols, uchar(0));
		const std::uint64_t bit = std::uint64_t(1) << idx;
		int n = 0;
		for (int r = 0; r < bits.rows; ++r)
			for (int c = 0; c < bits.cols; ++c)
				if (bits(r, c) & bit)
				{
					m.mask(r, c) = 255;
					m.bounds = n++ ? (m.bounds | cv::Rect(c, r, 1, 1)) : cv::Rect(c, r, 1, 1);
				}
		if (n > 0) set.masks.push_back(std::move(m));
	}
	return set;
}

InstanceMaskSet RawlogMaskSource::masksFor(const MaskRequest& req)
{
	if (!req.obs) return {};
	return masksFromPixelLabels(*req.obs, m_space);
}
}  // namespace spf::frontend
