#pragma once
// Turns the absolute odometry poses of successive frames into the increments the motion
// model needs. Reversing is just a negative forward increment.

#include <mrpt/poses/CPose2D.h>

#include <optional>

namespace spf
{
class OdometryTracker
{
   public:
	/** The motion since the previous pose given (nullopt for the first one). */
	std::optional<mrpt::poses::CPose2D> update(const mrpt::poses::CPose2D& odometry)
	{
		std::optional<mrpt::poses::CPose2D> inc;
		if (m_last) inc = odometry - *m_last;  // expressed in the previous robot frame
		m_last = odometry;
		return inc;
	}

   private:
	std::optional<mrpt::poses::CPose2D> m_last;
};
}  // namespace spf
