#pragma once
// Masks carried in the rawlog: CObservation3DRangeScan::pixelLabels (as the simulator writes
// them). Every label index is one instance; its name gives the class ("trunk", "pole",
// optionally followed by an instance number: "trunk#3", "pole_12"). Labels with other names
// are ignored. The labels' image is the depth image when its size matches rangeImage, else
// the colour image (cameraParamsIntensity size); `space` can force either.

#include <optional>

#include "libspf/frontend/InstanceMask.h"

namespace spf::frontend
{
class RawlogMaskSource : public IMaskSource
{
   public:
	explicit RawlogMaskSource(std::optional<MaskImageSpace> space = std::nullopt) : m_space(space) {}
	InstanceMaskSet masksFor(const MaskRequest& request) override;
	std::string describe() const override { return "rawlog pixel labels"; }

   private:
	std::optional<MaskImageSpace> m_space;
};

/** The conversion itself (no request wrapper). Empty set when the observation has no labels. */
InstanceMaskSet masksFromPixelLabels(const mrpt::obs::CObservation3DRangeScan& obs,
	std::optional<MaskImageSpace> space = std::nullopt);

}  // namespace spf::frontend
