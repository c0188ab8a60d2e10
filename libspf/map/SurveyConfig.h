#pragma once
// How to turn a survey's features into rows of classified landmarks: which attribute gives
// the class and the row, how row-line surveys are filled with trunks, what is checked and
// whether a failed check is a warning or an error, and where the local frame's origin is.
// The defaults read the Riseholme schema; cfg/survey/riseholme.yaml spells them out.
// docs/survey.md documents every key.

#include <map>
#include <optional>
#include <string>

#include "libspf/core/Types.h"
#include "libspf/geo/GeoOrigin.h"
#include "libspf/geo/SurveyReader.h"

namespace spf
{
/** What a failed check does: `Warn` keeps going (the build report lists it, and says what
 * was done about it), `Error` stops the build with an spf::Error. */
enum class CheckPolicy
{
	Warn,
	Error
};

/** Where a feature's row id comes from: an attribute, optionally reduced by a regular
 * expression (ECMAScript, searched in the value; the first capture group, or the whole
 * match if there is none, is the row id). */
struct RowIdRule
{
	std::string attribute;
	std::string pattern;  //!< empty: the attribute's value is the row id
};

struct SurveyConfig
{
	/** Reader options: layer, CSV columns, CRS assumed for sources that declare none, and
	 * the attribute naming features in messages (`id_attribute`). */
	SurveyReadOptions read;

	// --- classes of point features
	std::string classAttribute = "feature_type";
	/** Survey value -> landmark class (trunk or pole). */
	std::map<std::string, LandmarkClass> classValues = {
		{"vine", LandmarkClass::Trunk}, {"row_post", LandmarkClass::Pole}};
	/** A point feature whose class value is not in classValues: Error, or Warn = skip it. */
	CheckPolicy unknownClassPolicy = CheckPolicy::Error;

	// --- rows of point features, per survey class value ("default" applies to the others)
	std::map<std::string, RowIdRule> rowRules = {
		{"vine", {"vine_vine_row_id", ""}}, {"row_post", {"row_post_id", R"(^(row_\d+)_post_\d+$)"}}};

	// --- row-line surveys: each (Multi)LineString feature is a row; its vertices are posts
	struct RowLines
	{
		RowIdRule row{"row_id", ""};
		double trunkSpacing = 1.4;	//!< [m] between consecutive trunks within a span
		double postClearance = 0.6;	 //!< [m] minimum distance of a trunk from a post
	} rowLines;

	// --- what a survey of trunks and posts leaves out at the ends of the rows
	/** [m] Every trellis row ends in an end (anchor) assembly beyond its outermost post: a
	 * leaning end post, anchor wires, a ground anchor. Surveys record the posts, not the
	 * assembly, yet a 2D LiDAR sees it, along the row's line, up to this far beyond the
	 * row's outermost landmark. > 0: the map continues each row by this much, with a pole
	 * landmark at the far end (joined by a pole wall). 0: the survey as it is. */
	double endAssemblyLength = 0.0;

	// --- validation
	struct DistanceCheck
	{
		double distance;  //!< [m]
		CheckPolicy policy;
	};
	/** Two landmarks closer than this are duplicates (Warn: the later one is dropped). */
	DistanceCheck duplicates{0.10, CheckPolicy::Error};
	/** A landmark farther than this from its row's line (Warn: it is kept). */
	DistanceCheck offRow{0.50, CheckPolicy::Error};
	/** Rows with fewer landmarks (Warn: the row is kept, without walls if it has < 2). */
	int minLandmarksPerRow = 2;
	CheckPolicy shortRowPolicy = CheckPolicy::Error;

	/** Origin of the local ENU frame; nullopt: the survey's centroid (mean lat/lon/height
	 * of every surveyed coordinate). */
	std::optional<GeodeticPoint> origin;

	/** Turns every Warn policy into Error (`spf map build --strict`). */
	void makeStrict();
};

/** Reads a YAML survey configuration; keys absent from the file keep the defaults above;
 * unknown keys and invalid values are spf::Errors naming the file and key. */
SurveyConfig loadSurveyConfig(const std::string& yamlPath);

std::string_view policyName(CheckPolicy p);

}  // namespace spf
