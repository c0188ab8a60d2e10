#include "libspf/frontend/SemanticScanBuilder.h"

#include <limits>

#include <mrpt/config/CConfigFileBase.h>

#include <algorithm>
#include <cmath>
#include <ostream>

#include "libspf/core/Error.h"
#include "libspf/core/NumericRange.h"
#include "libspf/core/YamlSection.h"

namespace spf::frontend
{
UnknownClassPolicy parseUnknownClassPolicy(const std::string& s)
{
	if (s == "drop") return UnknownClassPolicy::Drop;
	if (s == "trunk") return UnknownClassPolicy::Trunk;
	if (s == "pole") return UnknownClassPolicy::Pole;
	throw Error("unknown_class must be drop, trunk or pole (got '" + s + "')");
}

void TSemanticScanBuilderOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& c, const std::string& s)
{
	maxRange = readNumber(c, s, "max_range", maxRange);
	minRange = readNumber(c, s, "min_range", minRange);
	semanticRadius = readNumber(c, s, "semantic_radius", semanticRadius);
	const int cap = readInteger(c, s, "max_background_beams", int(maxBackgroundBeams));
	if (cap < 0) throw Error("[" + s + "] max_background_beams must be >= 0 (0 = no cap)");
	maxBackgroundBeams = unsigned(cap);
	const int nFree = readInteger(c, s, "free_beams", int(freeBeams));
	if (nFree < 0) throw Error("[" + s + "] free_beams must be >= 0 (0 = none)");
	freeBeams = unsigned(nFree);
	const std::string u = c.read_string(s, "unknown_class", "");
	if (!u.empty()) unknownClass = parseUnknownClassPolicy(u);
	const std::string k = c.read_string(s, "classes", "");
	if (k == "all") onlyClass.reset();
	else if (k == "pole") onlyClass = LandmarkClass::Pole;
	else if (k == "trunk") onlyClass = LandmarkClass::Trunk;
	else if (!k.empty()) throw Error("[" + s + "] classes must be all, pole or trunk (got '" + k + "')");
	validate();
}

void TSemanticScanBuilderOptions::dumpToTextStream(std::ostream& o) const
{
	o << "maxRange=" << maxRange << " minRange=" << minRange << " semanticRadius=" << semanticRadius
	  << " maxBackgroundBeams=" << maxBackgroundBeams << " freeBeams=" << freeBeams << " unknownClass="
	  << (unknownClass == UnknownClassPolicy::Drop ? "drop" : unknownClass == UnknownClassPolicy::Trunk ? "trunk" : "pole")
	  << " classes=" << (!onlyClass ? "all" : *onlyClass == LandmarkClass::Pole ? "pole" : "trunk") << "\n";
}

void TSemanticScanBuilderOptions::validate() const
{
	const OptionCheck require("semantic scan builder");
	require(maxRange > 0 && minRange >= 0 && minRange < maxRange, "need 0 <= min_range < max_range");
	require(semanticRadius > 0, "semantic_radius must be > 0");
	require(onlyClass != LandmarkClass::Background, "classes must be all, pole or trunk");
}

namespace
{
std::optional<LandmarkClass> resolvedClass(const BevLandmark& l, UnknownClassPolicy unknown)
{
	if (l.cls) return l.cls;
	if (unknown == UnknownClassPolicy::Trunk) return LandmarkClass::Trunk;
	if (unknown == UnknownClassPolicy::Pole) return LandmarkClass::Pole;
	return std::nullopt;
}
}  // namespace

std::vector<BevLandmark> SemanticScanBuilder::selectClasses(std::vector<BevLandmark> landmarks) const
{
	if (!m_opts.onlyClass) return landmarks;
	const auto other = [&](const BevLandmark& l) { return resolvedClass(l, m_opts.unknownClass) != m_opts.onlyClass; };
	landmarks.erase(std::remove_if(landmarks.begin(), landmarks.end(), other), landmarks.end());
	return landmarks;
}

SemanticScanBuilder::SemanticScanBuilder(TSemanticScanBuilderOptions opts) : m_opts(std::move(opts))
{
	m_opts.validate();
}

namespace
{
/** A detected landmark of a usable class, in the robot frame. */
struct ClassedPoint
{
	double x, y;
	LandmarkClass cls;
};

std::vector<ClassedPoint> usableLandmarks(const std::vector<BevLandmark>& landmarks, const TSemanticScanBuilderOptions& o)
{
	std::vector<ClassedPoint> lms;
	for (const auto& l : landmarks)
	{
		if (!std::isfinite(l.x) || !std::isfinite(l.y)) throw Error("semantic scan builder: landmark with non-finite position");
		const std::optional<LandmarkClass> c = resolvedClass(l, o.unknownClass);
		if (!c || *c == LandmarkClass::Background || (o.onlyClass && *c != *o.onlyClass)) continue;
		lms.push_back({l.x, l.y, *c});
	}
	return lms;
}

/** The class of the nearest landmark within R_sem of the return's end point, else background. */
LandmarkClass classOfReturn(const PlanarScan& scan, double r, float bearing, const std::vector<ClassedPoint>& lms, double r2max)
{
	LandmarkClass cls = LandmarkClass::Background;
	if (lms.empty()) return cls;
	double gx, gy, gz;
	scan.sensorPose.composePoint(r * std::cos(double(bearing)), r * std::sin(double(bearing)), 0.0, gx, gy, gz);
	double best = r2max;
	for (const auto& l : lms)
	{
		const double d2 = (gx - l.x) * (gx - l.x) + (gy - l.y) * (gy - l.y);
		if (d2 <= best) best = d2, cls = l.cls;
	}
	return cls;
}

/** An evenly spaced subset (in scan order) of at most `cap` beams; 0: all. */
void thinEvenly(std::vector<SemanticBeam>& beams, std::size_t cap)
{
	if (cap == 0 || beams.size() <= cap) return;
	std::vector<SemanticBeam> kept;
	kept.reserve(cap);
	for (std::size_t k = 0; k < cap; ++k) kept.push_back(beams[k * beams.size() / cap]);
	beams.swap(kept);
}
}  // namespace

SemanticScanData SemanticScanBuilder::build(const PlanarScan& scan, const std::vector<BevLandmark>& landmarks) const
{
	scan.validate("semantic scan builder");
	SemanticScanData out;
	out.sensorPose = scan.sensorPose;
	out.maxRange = float(scan.maxRange > 0 ? std::min<double>(m_opts.maxRange, scan.maxRange) : m_opts.maxRange);
	const std::vector<ClassedPoint> lms = usableLandmarks(landmarks, m_opts);

	const double r2max = m_opts.semanticRadius * m_opts.semanticRadius;
	std::vector<SemanticBeam> background, freeSpace;
	out.beams.reserve(scan.size());
	for (std::size_t i = 0; i < scan.size(); ++i)
	{
		const double r = scan.ranges[i];
		// No return within range (none at all, or a farther one): a free-space beam.
		const bool farOrNone = !scan.valid[i] || (std::isfinite(r) && r > out.maxRange);
		if (farOrNone && std::isfinite(scan.angles[i]))
			freeSpace.push_back({SemanticBeam::kFreeSpace, scan.angles[i], LandmarkClass::Background});
		if (!scan.valid[i] || !(r >= m_opts.minRange) || !(r <= out.maxRange)) continue;
		const SemanticBeam b{float(r), scan.angles[i], classOfReturn(scan, r, scan.angles[i], lms, r2max)};
		(b.cls == LandmarkClass::Background ? background : out.beams).push_back(b);
	}
	thinEvenly(background, m_opts.maxBackgroundBeams);
	out.beams.insert(out.beams.end(), background.begin(), background.end());
	if (m_opts.freeBeams > 0)
	{
		thinEvenly(freeSpace, m_opts.freeBeams);
		out.beams.insert(out.beams.end(), freeSpace.begin(), freeSpace.end());
	}
	// Scan order (by bearing) makes the result easy to read and to compare.
	std::stable_sort(out.beams.begin(), out.beams.end(),
		[](const SemanticBeam& a, const SemanticBeam& b) { return a.bearing < b.bearing; });
	return out;
}
}  // namespace spf::frontend
