#include "libspf/frontend/DetectionEvaluation.h"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace spf::frontend
{
double DetectionScore::recall() const
{
	const int d = truePositives + falseNegatives;
	return d ? double(truePositives) / d : 0.0;
}
double DetectionScore::precision() const
{
	const int d = truePositives + falsePositives;
	return d ? double(truePositives) / d : 0.0;
}
double DetectionScore::meanMatchError() const { return truePositives ? sumMatchError / truePositives : 0.0; }
double DetectionScore::classRecall(LandmarkClass c) const
{
	const int d = refByClass[classIndex(c)];
	return d ? double(foundByClass[classIndex(c)]) / d : 0.0;
}
DetectionScore& DetectionScore::operator+=(const DetectionScore& o)
{
	truePositives += o.truePositives;
	falsePositives += o.falsePositives;
	falseNegatives += o.falseNegatives;
	for (std::size_t k = 0; k < kNumClasses; ++k)
	{
		refByClass[k] += o.refByClass[k];
		foundByClass[k] += o.foundByClass[k];
		classifiedByClass[k] += o.classifiedByClass[k];
		correctByClass[k] += o.correctByClass[k];
	}
	classified += o.classified;
	classCorrect += o.classCorrect;
	sumMatchError += o.sumMatchError;
	return *this;
}

DetectionScore scoreDetections(const std::vector<BevLandmark>& det,
	const std::vector<ReferenceLandmark>& ref, double gate, std::vector<DetectionMatch>* matches,
	std::vector<char>* falsePositive)
{
	if (matches) matches->clear();
	std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
	for (std::size_t i = 0; i < det.size(); ++i)
		for (std::size_t j = 0; j < ref.size(); ++j)
		{
			const double d = std::hypot(det[i].x - ref[j].x, det[i].y - ref[j].y);
			if (d <= gate) pairs.emplace_back(d, i, j);
		}
	std::sort(pairs.begin(), pairs.end());
	std::vector<char> detUsed(det.size(), 0), refUsed(ref.size(), 0);
	DetectionScore s;
	for (const auto& r : ref)
		if (r.counted) ++s.refByClass[classIndex(r.cls)];
	for (const auto& [d, i, j] : pairs)
	{
		if (detUsed[i] || refUsed[j]) continue;
		detUsed[i] = refUsed[j] = 1;
		if (!ref[j].counted) continue;	// absorbed: neither a hit nor a false alarm
		++s.truePositives;
		if (matches) matches->push_back({i, j});
		++s.foundByClass[classIndex(ref[j].cls)];
		s.sumMatchError += d;
		if (det[i].cls)
		{
			++s.classified;
			s.classCorrect += *det[i].cls == ref[j].cls;
			++s.classifiedByClass[classIndex(ref[j].cls)];
			s.correctByClass[classIndex(ref[j].cls)] += *det[i].cls == ref[j].cls;
		}
	}
	for (std::size_t i = 0; i < det.size(); ++i) s.falsePositives += !detUsed[i];
	if (falsePositive)
	{
		falsePositive->resize(det.size());
		for (std::size_t i = 0; i < det.size(); ++i) (*falsePositive)[i] = !detUsed[i];
	}
	for (std::size_t j = 0; j < ref.size(); ++j) s.falseNegatives += ref[j].counted && !refUsed[j];
	return s;
}
}  // namespace spf::frontend
