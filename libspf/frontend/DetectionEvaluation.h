#pragma once
// Scoring detected landmarks against reference landmarks of the same frame: one-to-one
// greedy matching by distance within a gate, then recall / precision per class.

#include <array>
#include <vector>

#include "libspf/frontend/FrontendTypes.h"

namespace spf::frontend
{
struct ReferenceLandmark
{
	double x = 0, y = 0;  //!< same frame as the detections
	LandmarkClass cls = LandmarkClass::Trunk;
	bool counted = true;  //!< false: may be detected (not a false positive) but not required
};

struct DetectionScore
{
	int truePositives = 0, falsePositives = 0, falseNegatives = 0;
	std::array<int, kNumClasses> refByClass{}, foundByClass{};	//!< counted references / matched
	int classified = 0, classCorrect = 0;  //!< matched detections that carry a class / right class
	std::array<int, kNumClasses> classifiedByClass{}, correctByClass{};	 //!< the same, per reference class
	double sumMatchError = 0;  //!< over true positives [m]

	double recall() const;
	double precision() const;
	double meanMatchError() const;
	double classRecall(LandmarkClass c) const;
	DetectionScore& operator+=(const DetectionScore& o);
};

/** A true positive: detection index, reference index. */
struct DetectionMatch
{
	std::size_t detection = 0, reference = 0;
};

/** Greedy nearest-pair matching within `gate` [m]. Uncounted references can absorb a
 * detection but never count as missed. `matches`, if given, receives the true positives;
 * `falsePositive`, if given, flags per detection the false positives. */
DetectionScore scoreDetections(const std::vector<BevLandmark>& detections,
	const std::vector<ReferenceLandmark>& references, double gate,
	std::vector<DetectionMatch>* matches = nullptr, std::vector<char>* falsePositive = nullptr);

}  // namespace spf::frontend
