#pragma once
// Per-frame mask files next to a dataset, for users who run their own segmentation network.
//
// Layout (see docs/frontend.md): a directory with, per frame,
//   <key>.png  single-channel 8- or 16-bit image, each pixel = instance id (0 = no instance),
//              the size of the colour image (or of the depth image, with space = depth);
//   <key>.csv  the class table: header "id,class[,score]", one line per instance id,
//              class = trunk | pole (post accepted).
// A directory-wide "classes.csv" (same format) is used for frames without their own table
// (ids that mean the same class in every frame). <key> is the request's frameKey, or its
// frameIndex zero-padded to `indexDigits`. A frame without a PNG has no masks (counted,
// missingFiles()).

#include <map>
#include <optional>

#include "libspf/frontend/InstanceMask.h"

namespace spf::frontend
{
struct PngMaskSourceOptions
{
	MaskImageSpace space = MaskImageSpace::Colour;
	int indexDigits = 5;
};

class PngMaskSource : public IMaskSource
{
   public:
	explicit PngMaskSource(std::string directory, PngMaskSourceOptions opts = {});
	InstanceMaskSet masksFor(const MaskRequest& request) override;
	std::string describe() const override { return "mask PNGs in " + m_dir; }
	MissingMaskFiles missingFiles() const override { return m_missing; }

   private:
	struct Entry
	{
		LandmarkClass cls;
		float score;
	};
	using ClassTable = std::map<int, Entry>;
	static ClassTable readClassTable(const std::string& path);

	std::string m_dir;
	PngMaskSourceOptions m_opts;
	std::optional<ClassTable> m_shared;	 // classes.csv
	MissingMaskFiles m_missing;
};

}  // namespace spf::frontend
