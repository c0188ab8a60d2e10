#pragma once
// What turns one frame of raw sensor data into the semantic scan the filter scores: the
// camera path (instance masks + depth -> BEV landmarks -> labelled LiDAR beams) or the
// LiDAR-only path (trunks and posts detected in the scan itself).

#include <mrpt/math/TPose2D.h>

#include <memory>
#include <optional>
#include <string>

#include "libspf/frontend/InstanceMask.h"
#include "libspf/io/RawlogFrameReader.h"
#include "libspf/obs/CObservationSemanticScan.h"

namespace YAML
{
class Node;
}

namespace spf
{
class CSemanticWallMap;

class ISemanticFrontEnd
{
   public:
	virtual ~ISemanticFrontEnd() = default;

	/** The semantic scan of a frame; never null (a frame without a LiDAR scan gives an
	 * observation without beams). `posePrior` is the filter's current estimate, for
	 * front-ends that resolve classes against the map; nullopt before initialisation. */
	virtual CObservationSemanticScan::Ptr process(
		const RawlogFrame& frame, const std::optional<mrpt::math::TPose2D>& posePrior) = 0;

	/** "lidar" or "camera". */
	virtual std::string name() const = 0;

	/** Camera frames whose mask file was not found so far (none for front-ends that read no
	 * mask files). */
	virtual frontend::MissingMaskFiles missingMaskFiles() const { return {}; }
};

/** Builds the front-end described by the `frontend` section of a localiser config
 * (`type: lidar | camera` plus that front-end's parameters). Throws spf::Error naming
 * `where` for unknown types or keys. */
std::unique_ptr<ISemanticFrontEnd> makeSemanticFrontEnd(
	const YAML::Node& frontendSection, std::shared_ptr<const CSemanticWallMap> map, const std::string& where);
}  // namespace spf
