#pragma once
// Basic vocabulary shared by the whole library: landmark classes, landmarks and walls
// in the map's local metric (ENU) frame.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace spf
{
/** Semantic class of a landmark, a wall or an observed beam. The numeric values are
 * part of the serialized formats: never renumber. */
enum class LandmarkClass : std::uint8_t
{
	Background = 0,
	Trunk = 1,
	Pole = 2
};

/** Number of classes, for per-class arrays indexed by `classIndex()`. */
constexpr std::size_t kNumClasses = 3;

constexpr std::size_t classIndex(LandmarkClass c) { return static_cast<std::size_t>(c); }

/** "background", "trunk" or "pole". */
std::string_view className(LandmarkClass c);

/** Inverse of className(); also accepts "post" for poles. Case-insensitive. */
std::optional<LandmarkClass> parseClassName(std::string_view name);

/** A surveyed landmark in the local frame [m]. */
struct Landmark
{
	double x = 0, y = 0;
	LandmarkClass cls = LandmarkClass::Trunk;
	int row = 0;  //!< row index (0-based, order of the rows in the map)
	std::string id;	 //!< the survey's feature name/id, for messages and exports
};

/** A semantic wall: the segment between two consecutive landmarks of a row. */
struct Wall
{
	double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
	LandmarkClass cls = LandmarkClass::Trunk;
	int row = 0;
};

}  // namespace spf
