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
	/** `scale` multiplies the translation of every increment (wheel odometry calibration). */
	explicit OdometryTracker(double scale = 1.0) : m_scale(scale) {}

	/** The motion since the previous pose given (nullopt for the first one). */
	std::optional<mrpt::poses::CPose2D> update(const mrpt::poses::CPose2D& odometry)
	{
		std::optional<mrpt::poses::CPose2D> inc;
		if (m_last)
		{
			const mrpt::poses::CPose2D d = odometry - *m_last;	// in the previous robot frame
			inc = mrpt::poses::CPose2D(m_scale * d.x(), m_scale * d.y(), d.phi());
		}
		m_last = odometry;
		return inc;
	}

   private:
	double m_scale;
	std::optional<mrpt::poses::CPose2D> m_last;
};
}  // namespace spf
