#pragma once
// nav2_amcl's differential-drive odometry model ("diff", nav2_amcl::DifferentialMotionModel,
// Thrun et al., Probabilistic Robotics, table 5.6): the odometry increment is split into a
// first rotation, a translation and a second rotation; each is perturbed by zero-mean Gaussian
// noise whose *variance* grows with the squares of the increment:
//   sigma_rot1^2  = alpha1 * rot1'^2 + alpha2 * trans^2
//   sigma_trans^2 = alpha3 * trans^2 + alpha4 * (rot1'^2 + rot2'^2)
//   sigma_rot2^2  = alpha1 * rot2'^2 + alpha2 * trans^2
// where rot' = min(|rot|, |pi - |rot||) (backward motion is treated like forward motion), and
// rot1 = 0 when the translation is below 1 cm (a turn on the spot).
//
// MRPT's mmThrun is not this model: its standard deviations grow *linearly*
// (alfa1 * |rot| + alfa2 * trans), it has no backward symmetry and no guard for a turn on the
// spot (see docs/evaluation.md and tests/baseline/test_AmclMotionModel.cpp).

#include <mrpt/math/TPose2D.h>

#include <random>

namespace spf
{
/** The rotation / translation / rotation decomposition of an odometry increment (expressed in
 * the frame of the pose it starts from) and the standard deviations amcl draws with. */
struct DiffMotionIncrement
{
	double rot1 = 0, trans = 0, rot2 = 0;
	double sigmaRot1 = 0, sigmaTrans = 0, sigmaRot2 = 0;
};

struct DiffMotionAlphas
{
	double alpha1 = 0.2;  //!< rotation noise from rotation [rad^2/rad^2]
	double alpha2 = 0.2;  //!< rotation noise from translation [rad^2/m^2]
	double alpha3 = 0.2;  //!< translation noise from translation [m^2/m^2]
	double alpha4 = 0.2;  //!< translation noise from rotation [m^2/rad^2]
};

/** Decomposes `increment` (dx, dy in the start pose's frame, dyaw) as nav2_amcl does. */
DiffMotionIncrement decomposeDiffMotion(const mrpt::math::TPose2D& increment, const DiffMotionAlphas& a);

/** Moves `pose` by one noisy draw of the decomposed increment (nav2_amcl's sampling step). */
void sampleDiffMotion(mrpt::math::TPose2D& pose, const DiffMotionIncrement& m, std::mt19937_64& rng);
}  // namespace spf
