#include "libspf/io/CompressedFrames.h"

#include <mrpt/io/CMemoryStream.h>
#include <mrpt/io/CStream.h>
#include <mrpt/serialization/CArchive.h>

#include <lz4.h>

#include <cstring>

#include "libspf/core/Error.h"

namespace spf
{
namespace
{
using mrpt::obs::CObservation3DRangeScan;
using mrpt::obs::TPixelLabelInfo;
using mrpt::obs::TPixelLabelInfoBase;

// Serializes into a byte vector, appending (its capacity is kept between frames).
class ByteSink : public mrpt::io::CStream
{
   public:
	explicit ByteSink(std::vector<std::uint8_t>& bytes) : m_bytes(bytes) { m_bytes.clear(); }
	size_t Read(void*, size_t) override { throw Error("held frames: the serialization buffer is write-only"); }
	size_t Write(const void* buffer, size_t count) override
	{
		const auto* p = static_cast<const std::uint8_t*>(buffer);
		m_bytes.insert(m_bytes.end(), p, p + count);
		return count;
	}
	uint64_t Seek(int64_t, CStream::TSeekOrigin) override
	{
		throw Error("held frames: the serialization buffer cannot seek");
	}
	uint64_t getTotalBytesCount() const override { return m_bytes.size(); }
	uint64_t getPosition() const override { return m_bytes.size(); }

   private:
	std::vector<std::uint8_t>& m_bytes;
};

template <typename T>
void appendRaw(std::vector<std::uint8_t>& out, const mrpt::math::CMatrixDynamic<T>& m)
{
	if (m.rows() == 0 || m.cols() == 0) return;
	const auto* p = reinterpret_cast<const std::uint8_t*>(&m(0, 0));  // row-major, contiguous
	out.insert(out.end(), p, p + sizeof(T) * std::size_t(m.rows()) * std::size_t(m.cols()));
}

template <typename T>
const std::uint8_t* readRaw(const std::uint8_t* p, std::size_t rows, std::size_t cols, mrpt::math::CMatrixDynamic<T>& m)
{
	m.resize(rows, cols);
	if (rows == 0 || cols == 0) return p;
	const std::size_t n = sizeof(T) * rows * cols;
	std::memcpy(&m(0, 0), p, n);
	return p + n;
}

// Calls f(label matrix) for MRPT's label infos of 1, 2, 4 and 8 bytes per pixel; false for
// any other kind.
template <typename Info, typename F>
bool withLabelMatrix(Info& info, F&& f)
{
	if (auto* p = dynamic_cast<std::conditional_t<std::is_const_v<Info>, const TPixelLabelInfo<1>, TPixelLabelInfo<1>>*>(&info))
		return f(p->pixelLabels), true;
	if (auto* p = dynamic_cast<std::conditional_t<std::is_const_v<Info>, const TPixelLabelInfo<2>, TPixelLabelInfo<2>>*>(&info))
		return f(p->pixelLabels), true;
	if (auto* p = dynamic_cast<std::conditional_t<std::is_const_v<Info>, const TPixelLabelInfo<4>, TPixelLabelInfo<4>>*>(&info))
		return f(p->pixelLabels), true;
	if (auto* p = dynamic_cast<std::conditional_t<std::is_const_v<Info>, const TPixelLabelInfo<8>, TPixelLabelInfo<8>>*>(&info))
		return f(p->pixelLabels), true;
	return false;
}

// The label info without its matrix (names and everything else kept), or null for a kind
// withLabelMatrix does not know.
TPixelLabelInfoBase::Ptr labelsWithoutMatrix(const TPixelLabelInfoBase& info)
{
	TPixelLabelInfoBase::Ptr out;
	auto copy = [&](auto* typed) {
		using T = std::remove_const_t<std::remove_pointer_t<decltype(typed)>>;
		if (out || !typed) return;
		auto c = std::make_shared<T>(*typed);
		c->pixelLabels.resize(0, 0);
		out = c;
	};
	copy(dynamic_cast<const TPixelLabelInfo<1>*>(&info));
	copy(dynamic_cast<const TPixelLabelInfo<2>*>(&info));
	copy(dynamic_cast<const TPixelLabelInfo<4>*>(&info));
	copy(dynamic_cast<const TPixelLabelInfo<8>*>(&info));
	return out;
}
}  // namespace

void CompressedFrames::push_back(const RawlogFrame& frame)
{
	Held h;
	h.frame = frame;
	if (frame.camera)
	{
		h.frame.camera.reset();
		const CObservation3DRangeScan& cam = *frame.camera;
		CObservation3DRangeScan light(cam);
		if (cam.pixelLabels)
			if (auto labels = labelsWithoutMatrix(*cam.pixelLabels))
			{
				light.pixelLabels = labels;
				h.rawLabels = true;
			}
		ByteSink sink(m_serialized);
		mrpt::serialization::archiveFrom(sink) << light;
		h.serializedBytes = m_serialized.size();
		if (h.rawLabels)
			withLabelMatrix(*cam.pixelLabels, [&](const auto& m) {
				h.labelRows = std::size_t(m.rows());
				h.labelCols = std::size_t(m.cols());
				appendRaw(m_serialized, m);
			});
		if (m_serialized.size() > std::size_t(LZ4_MAX_INPUT_SIZE))
			throw Error("held frames: the camera observation of the frame at t = " + std::to_string(frame.stamp()) +
						" is larger than LZ4's 2 GB");
		const int n = int(m_serialized.size());
		m_compressed.resize(std::size_t(LZ4_compressBound(n)));
		const int size = LZ4_compress_default(reinterpret_cast<const char*>(m_serialized.data()),
			reinterpret_cast<char*>(m_compressed.data()), n, int(m_compressed.size()));
		if (size <= 0)
			throw Error("held frames: cannot compress the camera observation of the frame at t = " +
						std::to_string(frame.stamp()));
		h.camera.assign(m_compressed.begin(), m_compressed.begin() + size);
		h.cameraBytes = m_serialized.size();
		m_cameraBytes += h.camera.size();
	}
	m_frames.push_back(std::move(h));
}

RawlogFrame CompressedFrames::at(std::size_t k) const
{
	const Held& h = m_frames.at(k);
	RawlogFrame frame = h.frame;
	if (h.camera.empty()) return frame;
	m_inflated.resize(h.cameraBytes);
	const int size = LZ4_decompress_safe(reinterpret_cast<const char*>(h.camera.data()),
		reinterpret_cast<char*>(m_inflated.data()), int(h.camera.size()), int(m_inflated.size()));
	if (size < 0 || std::size_t(size) != h.cameraBytes)
		throw Error("held frames: cannot decompress the camera observation of frame " + std::to_string(k));
	mrpt::io::CMemoryStream mem;
	mem.assignMemoryNotOwn(m_inflated.data(), h.serializedBytes);
	frame.camera = std::dynamic_pointer_cast<CObservation3DRangeScan>(mrpt::serialization::archiveFrom(mem).ReadObject());
	if (!frame.camera) throw Error("held frames: frame " + std::to_string(k) + " holds no camera observation");
	const std::uint8_t* p = m_inflated.data() + h.serializedBytes;
	if (h.rawLabels) withLabelMatrix(*frame.camera->pixelLabels, [&](auto& m) { p = readRaw(p, h.labelRows, h.labelCols, m); });
	return frame;
}
}  // namespace spf
