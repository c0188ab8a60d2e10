#include <catch2/catch.hpp>

#include <cmath>
#include <mrpt/config/CConfigFileMemory.h>

#include "libspf/core/Error.h"
#include "libspf/frontend/SemanticScanBuilder.h"
#include "libspf/frontend/SyntheticScan.h"

using namespace spf;
using namespace spf::frontend;

namespace
{
// A ring of returns at 3 m, 360 beams.
PlanarScan ringScan(int n = 360, float r = 3.f)
{
	PlanarScan s;
	for (int i = 0; i < n; ++i)
	{
		s.angles.push_back(float(-M_PI + (i + 0.5) * 2 * M_PI / n));
		s.ranges.push_back(r);
		s.valid.push_back(1);
	}
	s.maxRange = 30;
	s.wrapsAround = true;
	return s;
}
BevLandmark lm(double x, double y, std::optional<LandmarkClass> c)
{
	BevLandmark l;
	l.x = x, l.y = y, l.cls = c;
	return l;
}
}  // namespace

TEST_CASE("Beams within R_sem of a landmark take its class, the others are background", "[frontend]")
{
	TSemanticScanBuilderOptions o;
	o.maxBackgroundBeams = 0;
	const auto out = SemanticScanBuilder(o).build(ringScan(), {lm(3, 0, LandmarkClass::Pole), lm(0, -3, LandmarkClass::Trunk)});
	REQUIRE(out.beams.size() == 360);
	int poles = 0, trunks = 0;
	for (const auto& b : out.beams)
	{
		const double x = b.range * std::cos(b.bearing), y = b.range * std::sin(b.bearing);
		const bool nearPole = std::hypot(x - 3, y) <= 0.5, nearTrunk = std::hypot(x, y + 3) <= 0.5;
		CHECK(b.cls == (nearPole ? LandmarkClass::Pole : nearTrunk ? LandmarkClass::Trunk : LandmarkClass::Background));
		poles += b.cls == LandmarkClass::Pole;
		trunks += b.cls == LandmarkClass::Trunk;
	}
	// Chord of 0.5 m at 3 m: 2*asin(0.25/3)... about +-9.6 deg -> ~19 beams of 1 deg.
	CHECK(poles >= 17);
	CHECK(poles <= 21);
	CHECK(trunks == poles);
}

TEST_CASE("Nearest landmark wins; unknown classes follow the policy", "[frontend]")
{
	TSemanticScanBuilderOptions o;
	o.maxBackgroundBeams = 0;
	const std::vector<BevLandmark> lms = {lm(3, 0.2, LandmarkClass::Pole), lm(3, -0.2, LandmarkClass::Trunk)};
	const auto out = SemanticScanBuilder(o).build(ringScan(), lms);
	for (const auto& b : out.beams)
	{
		const double y = b.range * std::sin(b.bearing), x = b.range * std::cos(b.bearing);
		if (x > 2.5 && std::abs(y) > 0.05 && std::abs(y) < 0.4)
			CHECK(b.cls == (y > 0 ? LandmarkClass::Pole : LandmarkClass::Trunk));
	}
	const std::vector<BevLandmark> unk = {lm(3, 0, std::nullopt)};
	CHECK(SemanticScanBuilder(o).build(ringScan(), unk).numSemantic() == 0);
	o.unknownClass = UnknownClassPolicy::Trunk;
	const auto t = SemanticScanBuilder(o).build(ringScan(), unk);
	CHECK(t.numSemantic() > 10);
	for (const auto& b : t.beams) CHECK(b.cls != LandmarkClass::Pole);
}

TEST_CASE("No detection: every valid return within range is a background beam", "[frontend]")
{
	TSemanticScanBuilderOptions o;
	o.maxBackgroundBeams = 0;
	auto scan = ringScan();
	for (int i = 0; i < 360; i += 3) scan.ranges[std::size_t(i)] = 4.5f;	 // beyond 4 m
	scan.valid[1] = 0;
	const auto out = SemanticScanBuilder(o).build(scan, {});
	CHECK(out.beams.size() == 360 - 120 - 1);
	CHECK(out.numSemantic() == 0);
	CHECK(out.maxRange == Approx(4.0));
}

TEST_CASE("Background cap keeps an evenly spaced subset and all semantic beams", "[frontend]")
{
	TSemanticScanBuilderOptions o;
	o.maxBackgroundBeams = 60;
	const auto out = SemanticScanBuilder(o).build(ringScan(), {lm(3, 0, LandmarkClass::Pole)});
	const std::size_t sem = out.numSemantic();
	CHECK(sem >= 17);
	CHECK(out.beams.size() == sem + 60);
	// Evenly spaced: the gaps between consecutive background bearings are all similar.
	std::vector<float> bg;
	for (const auto& b : out.beams)
		if (b.cls == LandmarkClass::Background) bg.push_back(b.bearing);
	double maxGap = 0;
	for (std::size_t i = 1; i < bg.size(); ++i)
		if (std::abs(bg[i]) > 0.5 && std::abs(bg[i - 1]) > 0.5) maxGap = std::max<double>(maxGap, bg[i] - bg[i - 1]);
	CHECK(maxGap < 2 * (2 * M_PI / 60));
	// 0 = no cap.
	o.maxBackgroundBeams = 0;
	CHECK(SemanticScanBuilder(o).build(ringScan(), {}).beams.size() == 360);
}

TEST_CASE("The LiDAR's pose on the robot is applied before the distance test", "[frontend]")
{
	TSemanticScanBuilderOptions o;
	o.maxBackgroundBeams = 0;
	o.semanticRadius = 0.2;
	auto scan = ringScan();
	// LiDAR mounted 1 m ahead of the base, looking backwards.
	scan.sensorPose = mrpt::poses::CPose3D(1.0, 0, 0.3, M_PI, 0, 0);
	// Landmark 2 m behind the base = 3 m behind... i.e. straight ahead of the sensor at 3 m.
	const auto out = SemanticScanBuilder(o).build(scan, {lm(-2, 0, LandmarkClass::Trunk)});
	REQUIRE(out.numSemantic() > 0);
	for (const auto& b : out.beams)
		if (b.cls == LandmarkClass::Trunk) CHECK(std::abs(b.bearing) < 0.1);	 // sensor-frame bearing
	CHECK(out.sensorPose.x() == Approx(1.0));
}

TEST_CASE("Scan builder rejects bad input", "[frontend]")
{
	CHECK_THROWS_AS(SemanticScanBuilder(TSemanticScanBuilderOptions{}).build(ringScan(), {lm(std::nan(""), 0, LandmarkClass::Pole)}),
		spf::Error);
	auto scan = ringScan();
	scan.valid.pop_back();
	CHECK_THROWS_AS(SemanticScanBuilder().build(scan, {}), spf::Error);
	TSemanticScanBuilderOptions o;
	o.semanticRadius = 0;
	CHECK_THROWS_AS(SemanticScanBuilder(o), spf::Error);
	mrpt::config::CConfigFileMemory cfg;
	cfg.write("s", "unknown_class", "tree");
	CHECK_THROWS_AS(o.loadFromConfigFile(cfg, "s"), spf::Error);
	cfg.write("s", "unknown_class", "pole");
	cfg.write("s", "max_background_beams", -1);
	CHECK_THROWS_AS(o.loadFromConfigFile(cfg, "s"), spf::Error);
}

TEST_CASE("classes keeps one class: the other's beams stay background and its landmarks are dropped", "[frontend]")
{
	TSemanticScanBuilderOptions o;
	o.maxBackgroundBeams = 0;
	o.unknownClass = UnknownClassPolicy::Trunk;
	const std::vector<BevLandmark> lms = {
		lm(3, 0, LandmarkClass::Pole), lm(0, -3, LandmarkClass::Trunk), lm(-3, 0, std::nullopt)};
	const auto countClass = [](const SemanticScanData& d, LandmarkClass c) {
		return std::count_if(d.beams.begin(), d.beams.end(), [c](const SemanticBeam& b) { return b.cls == c; });
	};
	const auto all = SemanticScanBuilder(o).build(ringScan(), lms);
	REQUIRE(countClass(all, LandmarkClass::Pole) > 10);
	REQUIRE(countClass(all, LandmarkClass::Trunk) > 20);  // the real trunk and the unknown one

	o.onlyClass = LandmarkClass::Pole;
	const SemanticScanBuilder poles(o);
	const auto p = poles.build(ringScan(), lms);
	CHECK(p.beams.size() == all.beams.size());
	CHECK(countClass(p, LandmarkClass::Trunk) == 0);
	CHECK(countClass(p, LandmarkClass::Pole) == countClass(all, LandmarkClass::Pole));
	const auto keptP = poles.selectClasses(lms);
	REQUIRE(keptP.size() == 1);
	CHECK(keptP[0].cls == LandmarkClass::Pole);

	o.onlyClass = LandmarkClass::Trunk;
	const SemanticScanBuilder trunks(o);
	CHECK(countClass(trunks.build(ringScan(), lms), LandmarkClass::Pole) == 0);
	CHECK(trunks.selectClasses(lms).size() == 2);  // the unknown one is a trunk by the policy
	o.unknownClass = UnknownClassPolicy::Drop;
	CHECK(SemanticScanBuilder(o).selectClasses(lms).size() == 1);
	o.onlyClass.reset();
	CHECK(SemanticScanBuilder(o).selectClasses(lms).size() == 3);  // all: unchanged

	mrpt::config::CConfigFileMemory cfg;
	TSemanticScanBuilderOptions loaded;
	cfg.write("s", "classes", "trunk");
	loaded.loadFromConfigFile(cfg, "s");
	CHECK(loaded.onlyClass == LandmarkClass::Trunk);
	cfg.write("s", "classes", "all");
	loaded.loadFromConfigFile(cfg, "s");
	CHECK(!loaded.onlyClass);
	cfg.write("s", "classes", "background");
	CHECK_THROWS_AS(loaded.loadFromConfigFile(cfg, "s"), spf::Error);
}

TEST_CASE("Free-space beams: no return within range, evenly spaced, off by default", "[frontend]")
{
	// 360 beams: 0-89 return at 3 m, 90-179 at 20 m (beyond max_range 5), 180-359 none.
	PlanarScan s = ringScan();
	for (int i = 90; i < 180; ++i) s.ranges[i] = 20.f;
	for (int i = 180; i < 360; ++i) s.valid[i] = 0;
	TSemanticScanBuilderOptions o;
	o.maxBackgroundBeams = 0;
	const auto none = SemanticScanBuilder(o).build(s, {});
	CHECK(none.beams.size() == 90);	 // only the returns within range
	for (const auto& b : none.beams) CHECK(std::isfinite(b.range));

	o.freeBeams = 27;
	const auto out = SemanticScanBuilder(o).build(s, {});
	std::vector<float> freeBearings;
	for (const auto& b : out.beams)
		if (b.isFreeSpace())
		{
			CHECK(b.range > 0);
			CHECK(b.cls == LandmarkClass::Background);
			freeBearings.push_back(b.bearing);
		}
	CHECK(out.beams.size() == 90 + 27);
	REQUIRE(freeBearings.size() == 27);
	// Every 10th of the 270 far or empty beams, in scan order: from beam 90 on, 10 degrees apart.
	for (std::size_t k = 0; k < freeBearings.size(); ++k)
		CHECK(freeBearings[k] == Approx(s.angles[90 + 10 * k]).margin(1e-6));

	const mrpt::config::CConfigFileMemory bad("[l]\nfree_beams=-1\n");
	TSemanticScanBuilderOptions b;
	CHECK_THROWS_WITH(b.loadFromConfigFile(bad, "l"), Catch::Contains("free_beams must be >= 0"));
}
