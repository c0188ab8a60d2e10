#pragma once
// The driven path (a serpentine through the corridors with semicircular headland turns) and
// the robot's motion along it over time, with scripted events: the exact ground truth.

#include <string>
#include <vector>

#include "libspf/io/TumTrajectory.h"
#include "libspf/sim/Site.h"

namespace spf::sim
{
struct TrajectoryParams
{
	std::string corridors = "inner";  //!< "inner" (between rows) or "all" (also both outer sides)
	bool reverse = false;  //!< drive the serpentine from its other end
	double speed = 0.6;	 //!< along corridors [m/s]
	double turnSpeed = 0.4;	 //!< in headland turns [m/s]
	double headlandExtension = 1.5;	 //!< drive this far past the row ends before turning [m]
	double startAt = 0;	 //!< start this far along the path [m]
	double maxDuration = 0;	 //!< stop after this long [s] (0: at the end of the path)
	/** A recorded route to follow instead of the serpentine: a TUM file (absolute path) in the
	 * site's frame, e.g. a real traverse's RTK ground truth. "" = the serpentine. */
	std::string route;
};

struct MotionEvent
{
	enum class Type
	{
		Stop,  //!< stand still for `duration` seconds
		Reverse,  //!< back up `distance` metres along the path, then drive on
		Kidnap	//!< teleport to path distance `to` (or by `jump` metres); odometry does not see it
	};
	Type type = Type::Stop;
	double at = 0;	//!< trigger time [s]
	double duration = 0;
	double distance = 0;
	bool absolute = false;	//!< kidnap: `to` is absolute, else relative jump
	double to = 0;
};

/** The serpentine in row-frame coordinates: lines and arcs, evaluated by arc length. */
class SerpentinePath
{
   public:
	SerpentinePath(const Site& site, const TrajectoryParams& params);

	double length() const { return m_length; }
	/** Local pose at arc length `d` (clamped to [0, length]): position and heading of travel. */
	void pose(double d, double& x, double& y, double& yaw) const;
	/** True on a headland turn at arc length d. */
	bool inTurn(double d) const;
	/** Distance from a local point to the path (sampled every 5 cm) is below `clearance`. */
	bool near(double x, double y, double clearance) const;
	int corridorCount() const { return m_corridors; }

   private:
	struct Piece
	{
		double s0, l0, theta0;	//!< start point and heading in the (s, l) plane
		double kappa;  //!< signed curvature in the (s, l) plane (0 for a line)
		double length;
		double start;  //!< arc length at the start of the piece
	};
	void rowFramePoint(double d, double& s, double& l, double& ds, double& dl) const;
	RowFrame m_frame;
	std::vector<Piece> m_pieces;
	double m_length = 0;
	bool m_reverse = false;
	int m_corridors = 0;
	std::vector<double> m_sampleX, m_sampleY;
	double m_bx0 = 0, m_by0 = 0, m_bx1 = 0, m_by1 = 0;
};

/** One ground-truth sample, at a frame time. */
struct TruthSample
{
	double t = 0;  //!< seconds since the start
	double x = 0, y = 0, yaw = 0;  //!< local ENU pose of the robot base
	double pathPos = 0;	 //!< arc length along the path
	bool teleported = false;  //!< a kidnap happened since the previous sample
	bool inTurn = false;
};

/** Motion along a recorded route: the route's positions at the frame times (linear
 * interpolation of its timestamps, so its speed profile and stops are kept), heading = the
 * direction of motion of that track (held while standing still),
 * positions averaged over +-0.5 m of path first, heading from a 2 m chord (the recorded fixes' jitter is no motion).
 * `reverse` drives it backwards in time (heading turned with the direction of motion);
 * `startAt` [m along the route] and `maxDuration` cut an excerpt. A sample is `inTurn` when
 * the heading changes faster than 10 deg/s. Throws spf::Error for fewer than 2 poses or times
 * that do not increase. */
std::vector<TruthSample> routeMotion(const std::vector<TumPose>& route, const TrajectoryParams& params, double rate);

/** Samples the motion at `rate` Hz from t = 0 until the path's end (or maxDuration). */
std::vector<TruthSample> simulateMotion(
	const SerpentinePath& path, const TrajectoryParams& params, std::vector<MotionEvent> events, double rate);
}  // namespace spf::sim
