#include <catch2/catch.hpp>

#include <cmath>

#include "libspf/core/Error.h"
#include "libspf/geo/TrackHeading.h"

namespace
{
double angleDiff(double a, double b) { return std::abs(std::remainder(a - b, 2 * M_PI)); }
}  // namespace

TEST_CASE("Track heading: direction of motion on a known path, held while standing", "[geo]")
{
	// East for 20 frames, standing 30 frames (9 s, longer than maxGap), north for 20 frames,
	// at 3.4 Hz and 0.5 m/s, with 2 mm of alternating jitter (RTK) while standing.
	std::vector<double> t, x, y;
	double px = 0, py = 0, time = 0;
	const double step = 0.5 / 3.4, dt = 1 / 3.4;
	auto add = [&](double jx = 0) {
		t.push_back(time);
		x.push_back(px + jx);
		y.push_back(py);
		time += dt;
	};
	for (int i = 0; i < 20; ++i, px += step) add();
	px -= step;
	for (int i = 0; i < 30; ++i) add(i % 2 ? 0.002 : -0.002);
	for (int i = 0; i < 20; ++i)
	{
		py += step;
		add();
	}
	const auto h = spf::computeTrackHeading(t, x, y);
	REQUIRE(h.yaw.size() == t.size());
	for (int i = 0; i < 20; ++i) CHECK(angleDiff(h.yaw[i], 0.0) < 0.02);
	// Standing: the last heading (east), not the 45-degree chord across the corner. The last
	// standing frame is where motion resumes: it may already point north.
	for (int i = 20; i < 49; ++i)
	{
		INFO("frame " << i);
		CHECK(angleDiff(h.yaw[i], 0.0) < 0.05);
	}
	CHECK_FALSE(h.reliable[35]);
	for (int i = 50; i < 70; ++i)
	{
		INFO("frame " << i);
		CHECK(angleDiff(h.yaw[i], M_PI / 2) < 0.02);
	}
}

TEST_CASE("Track heading: the start takes the first reliable heading", "[geo]")
{
	// Standing for 10 frames, then driving at 45 degrees.
	std::vector<double> t, x, y;
	for (int i = 0; i < 10; ++i) t.push_back(i * 0.3), x.push_back(0), y.push_back(0);
	for (int i = 1; i <= 20; ++i) t.push_back((9 + i) * 0.3), x.push_back(0.1 * i), y.push_back(0.1 * i);
	const auto h = spf::computeTrackHeading(t, x, y);
	for (int i = 0; i < 30; ++i)
	{
		INFO("frame " << i);
		CHECK(angleDiff(h.yaw[i], M_PI / 4) < 0.02);
	}
	CHECK_FALSE(h.reliable[0]);
	CHECK(h.reliable[15]);
}

TEST_CASE("Track heading: a window smooths a zig-zag; no motion gives no heading", "[geo]")
{
	std::vector<double> t, x, y;
	for (int i = 0; i < 100; ++i) t.push_back(i * 0.3), x.push_back(0.15 * i), y.push_back(i % 2 ? 0.03 : -0.03);
	spf::TrackHeadingOptions wide;
	wide.window = 2.0;
	const auto h = spf::computeTrackHeading(t, x, y, wide);
	for (int i = 10; i < 90; ++i) CHECK(angleDiff(h.yaw[i], 0.0) < 0.04);

	std::vector<double> still(5, 1.0), times{0, 1, 2, 3, 4};
	const auto none = spf::computeTrackHeading(times, still, still);
	CHECK(none.reliableCount == 0);
	CHECK(none.yaw[2] == 0.0);

	CHECK_THROWS_AS(spf::computeTrackHeading(times, still, {1.0}), spf::Error);
}
