#pragma once
// The heading of a vehicle from its position track alone (e.g. an RTK ground truth, which
// has no orientation): the direction of motion, smoothed over a distance window, held while
// the vehicle stands still.

#include <vector>

namespace spf
{
struct TrackHeadingOptions
{
	/** The heading at frame i is the direction of the chord between the nearest earlier and
	 * later positions at least window/2 away from position i [m]; a longer window smooths
	 * more (RTK jitter of 1 cm over 0.5 m is ~1 degree). */
	double window = 1.0;
	/** Those positions must be within this time of frame i [s]. With only one of them, the
	 * chord to it is used (starting, stopping, ends of the track); with none the vehicle is
	 * creeping and the frame keeps the last reliable heading. */
	double maxGap = 4.0;
	/** A frame whose steps to both neighbours are slower than this [m/s] is standing still
	 * and keeps the last reliable heading (RTK jitter is millimetres per frame). */
	double stopSpeed = 0.05;
};

struct TrackHeading
{
	std::vector<double> yaw;  //!< [rad], one per input position, in (-pi, pi]
	std::vector<bool> reliable;	 //!< false: held (stationary) or copied from the first reliable
	std::size_t reliableCount = 0;
};

/** Headings for positions (x, y) at times t (sorted, increasing). Frames before the first
 * reliable one take its heading; if no frame is reliable (the vehicle never moved window/2
 * within maxGap) every yaw is 0 and reliableCount is 0. Direction of motion = heading, so
 * reversing shows as a 180-degree turn. */
TrackHeading computeTrackHeading(
	const std::vector<double>& t, const std::vector<double>& x, const std::vector<double>& y,
	const TrackHeadingOptions& opts = {});
}  // namespace spf
