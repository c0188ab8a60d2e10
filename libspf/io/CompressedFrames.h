#pragma once
// Frames of a recording held in memory for a second pass over them (the smoother's backward
// pass). A frame's RGB-D observation (depth image, instance masks, colour image: nearly all of
// its size) is held compressed with LZ4 (fast; depth images and masks that are mostly zeros
// shrink tens of times), and restored anew when the frame is taken back; the other
// observations are kept as they are. The pixel-label matrix goes in as raw bytes (MRPT's
// serialization writes labels one element at a time: too slow for a megabyte per frame), the
// rest of the observation through MRPT's serialization, which restores every field it stores.
// A frame taken back is the frame given, observation for observation.

#include <cstdint>
#include <vector>

#include "libspf/io/RawlogFrameReader.h"

namespace spf
{
class CompressedFrames
{
   public:
	void push_back(const RawlogFrame& frame);
	std::size_t size() const { return m_frames.size(); }
	/** Frame k as it was given, with a camera observation of its own (not thread-safe: one
	 * decompression buffer). */
	RawlogFrame at(std::size_t k) const;
	/** Bytes of the compressed camera observations. */
	std::size_t compressedCameraBytes() const { return m_cameraBytes; }

   private:
	struct Held
	{
		RawlogFrame frame;	//!< without its camera observation
		/** The camera observation, compressed (LZ4): its MRPT serialization without the label
		 * matrix (`serializedBytes`), then the label matrix as raw bytes. */
		std::vector<std::uint8_t> camera;
		std::size_t cameraBytes = 0, serializedBytes = 0;  //!< uncompressed
		std::size_t labelRows = 0, labelCols = 0;
		bool rawLabels = false;	 //!< the label matrix is among the raw bytes
	};
	std::vector<Held> m_frames;
	std::size_t m_cameraBytes = 0;
	// Buffers kept from one frame to the next (a camera observation is megabytes: no new
	// allocation per frame once they are large enough). at() uses its own: const, not shared.
	std::vector<std::uint8_t> m_serialized, m_compressed;
	mutable std::vector<std::uint8_t> m_inflated;
};
}  // namespace spf
