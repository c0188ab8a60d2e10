#include "libspf/eval/PoseError.h"

#include <cmath>
#include <string>

#include "libspf/core/Error.h"

namespace spf::eval
{
namespace
{
void requireSameSize(const std::vector<Pose3>& ref, const std::vector<Pose3>& est, const char* what)
{
	if (ref.size() != est.size())
		throw Error(
			std::string(what) + ": reference and estimate differ in size (" + std::to_string(ref.size()) +
			" vs " + std::to_string(est.size()) + "); associate them first");
}

double rotationAngleDeg(const Eigen::Matrix3d& R)
{
	const Eigen::Quaterniond q(R);
	// 2 atan2(|v|, |w|) is accurate for small and large angles alike (acos of the trace is not).
	return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w())) * 180.0 / M_PI;
}
}  // namespace

Pose3 toPose(const TumPose& p)
{
	Eigen::Quaterniond q(p.qw, p.qx, p.qy, p.qz);
	q.normalize();
	Pose3 T = Pose3::Identity();
	T.linear() = q.toRotationMatrix();
	T.translation() = Eigen::Vector3d(p.x, p.y, p.z);
	return T;
}

std::vector<Pose3> toPoses(const std::vector<TumPose>& poses, const std::vector<std::size_t>& index)
{
	std::vector<Pose3> out;
	if (index.empty())
		for (const auto& p : poses) out.push_back(toPose(p));
	else
		for (auto i : index) out.push_back(toPose(poses.at(i)));
	return out;
}

Pose3 projectToPlane(const Pose3& p)
{
	const Eigen::Matrix3d& R = p.linear();
	const double yaw = std::atan2(R(1, 0), R(0, 0));
	Pose3 out = Pose3::Identity();
	out.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
	out.translation() = Eigen::Vector3d(p.translation().x(), p.translation().y(), 0.0);
	return out;
}

std::vector<double> apeTranslation(const std::vector<Pose3>& ref, const std::vector<Pose3>& est)
{
	requireSameSize(ref, est, "APE");
	std::vector<double> e;
	e.reserve(ref.size());
	for (std::size_t i = 0; i < ref.size(); ++i) e.push_back((est[i].translation() - ref[i].translation()).norm());
	return e;
}

std::vector<double> apeRotationDeg(const std::vector<Pose3>& ref, const std::vector<Pose3>& est)
{
	requireSameSize(ref, est, "APE");
	std::vector<double> e;
	e.reserve(ref.size());
	for (std::size_t i = 0; i < ref.size(); ++i)
		e.push_back(rotationAngleDeg(ref[i].linear().transpose() * est[i].linear()));
	return e;
}

IndexPairs rpePairs(const std::vector<Pose3>& est, double delta, DeltaUnit unit)
{
	if (!(delta > 0) || !std::isfinite(delta)) throw Error("RPE: delta must be a positive finite number");
	std::vector<std::size_t> ids;
	if (unit == DeltaUnit::Frames)
	{
		if (delta != std::floor(delta)) throw Error("RPE: delta must be an integer number of frames");
		// (a step beyond the trajectory gives no pair; the cast of a huge double is undefined)
		const auto step = delta < static_cast<double>(est.size()) ? static_cast<std::size_t>(delta) : est.size();
		for (std::size_t i = 0; i < est.size(); i += step) ids.push_back(i);
	}
	else if (!est.empty())
	{
		ids.push_back(0);
		double path = 0;
		for (std::size_t i = 1; i < est.size(); ++i)
		{
			path += (est[i].translation() - est[i - 1].translation()).norm();
			if (path >= delta)
			{
				ids.push_back(i);
				path = 0;
			}
		}
	}
	IndexPairs pairs;
	for (std::size_t k = 1; k < ids.size(); ++k) pairs.emplace_back(ids[k - 1], ids[k]);
	if (pairs.empty())
		throw Error(
			"RPE: delta " + std::to_string(delta) + (unit == DeltaUnit::Frames ? " frames" : " m") +
			" gives no pose pair on a trajectory of " + std::to_string(est.size()) + " poses" +
			(est.size() < 2 ? " (the RPE needs at least 2 poses)" : ""));
	return pairs;
}

Pose3 rpeErrorPose(const Pose3& Qi, const Pose3& Qj, const Pose3& Pi, const Pose3& Pj)
{
	return (Qi.inverse() * Qj).inverse() * (Pi.inverse() * Pj);
}

std::vector<double> rpeTranslation(const std::vector<Pose3>& ref, const std::vector<Pose3>& est, const IndexPairs& pairs)
{
	requireSameSize(ref, est, "RPE");
	std::vector<double> e;
	e.reserve(pairs.size());
	for (const auto& [i, j] : pairs) e.push_back(rpeErrorPose(ref[i], ref[j], est[i], est[j]).translation().norm());
	return e;
}

std::vector<double> rpeRotationDeg(const std::vector<Pose3>& ref, const std::vector<Pose3>& est, const IndexPairs& pairs)
{
	requireSameSize(ref, est, "RPE");
	std::vector<double> e;
	e.reserve(pairs.size());
	for (const auto& [i, j] : pairs) e.push_back(rotationAngleDeg(rpeErrorPose(ref[i], ref[j], est[i], est[j]).linear()));
	return e;
}

std::vector<double> rpeTranslationWorld(
	const std::vector<Pose3>& ref, const std::vector<Pose3>& est, const IndexPairs& pairs)
{
	requireSameSize(ref, est, "RPE");
	std::vector<double> e;
	e.reserve(pairs.size());
	for (const auto& [i, j] : pairs)
	{
		const Eigen::Vector3d dEst = est[j].translation() - est[i].translation();
		const Eigen::Vector3d dRef = ref[j].translation() - ref[i].translation();
		e.push_back((dEst - dRef).norm());
	}
	return e;
}
}  // namespace spf::eval
