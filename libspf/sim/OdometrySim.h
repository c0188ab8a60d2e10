#pragma once
// Simulated wheel odometry: the true increments between frames, corrupted by a scale error,
// random longitudinal/lateral slip, a heading drift and a turn-dependent rotation error (scale
// and noise: skid-steer robots over-rotate in turns), integrated into an odometry-frame pose
// that starts at the identity (like a robot's own odom frame, unrelated to the map).

#include <mrpt/poses/CPose2D.h>

#include <random>

#include "libspf/sim/Trajectory.h"

namespace spf::sim
{
struct OdometryParams
{
	double scaleError = 0.01;  //!< measured distance = (1 + scaleError) * true distance
	double slipSigma = 0.01;  //!< longitudinal slip: std of the relative error per step [-]
	double lateralSlipSigma = 0.005;  //!< lateral slip per metre travelled [m/m]
	double headingDriftDegPerM = 0.1;  //!< systematic heading drift per metre travelled
	double headingNoiseDegPerSqrtM = 0.2;  //!< random-walk heading noise [deg/sqrt(m)]
	double headingScaleError = 0.0;	 //!< measured turn = (1 + e) * true turn (skid-steer over-rotation: e > 0)
	/** Random error of the measured turn, growing with the angle turned: a turn of a radians
	 * gets a zero-mean error of std turnNoise * sqrt(a) (slip that varies from turn to turn) [deg/sqrt(rad)]. */
	double turnNoiseDegPerSqrtRad = 0.0;
};

class OdometrySim
{
   public:
	explicit OdometrySim(const OdometryParams& p) : m_p(p) {}
	/** Odometry pose for the next frame. The first call returns the identity; a teleported
	 * sample adds no motion (the wheels did not turn). */
	mrpt::poses::CPose2D step(const TruthSample& s, std::mt19937_64& rng);

   private:
	OdometryParams m_p;
	bool m_started = false;
	TruthSample m_prev;
	mrpt::poses::CPose2D m_odom;
};
}  // namespace spf::sim
