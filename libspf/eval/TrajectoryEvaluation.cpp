#include "libspf/eval/TrajectoryEvaluation.h"

namespace spf::eval
{
Pose3 applySimilarity(const Sim3& T, const Pose3& p)
{
	Pose3 out = Pose3::Identity();
	out.linear() = T.R * p.linear();
	out.translation() = T.apply(p.translation());
	return out;
}

std::vector<Eigen::Vector2d> planarPositions(const std::vector<Pose3>& poses)
{
	std::vector<Eigen::Vector2d> xy;
	xy.reserve(poses.size());
	for (const Pose3& p : poses) xy.push_back(p.translation().head<2>());
	return xy;
}

namespace
{
Sim3 estimateAlignment(
	const std::vector<Pose3>& ref, const std::vector<Pose3>& est, bool planar, bool withScale)
{
	const auto n = static_cast<Eigen::Index>(ref.size());
	if (planar)
	{
		Eigen::Matrix2Xd x(2, n), y(2, n);
		for (Eigen::Index i = 0; i < n; ++i)
		{
			x.col(i) = est[i].translation().head<2>();
			y.col(i) = ref[i].translation().head<2>();
		}
		const Sim2 T2 = umeyamaAlignment2D(x, y, withScale);
		Sim3 T;
		T.R.topLeftCorner<2, 2>() = T2.R;
		T.t.head<2>() = T2.t;
		T.scale = T2.scale;
		return T;
	}
	Eigen::Matrix3Xd x(3, n), y(3, n);
	for (Eigen::Index i = 0; i < n; ++i)
	{
		x.col(i) = est[i].translation();
		y.col(i) = ref[i].translation();
	}
	return umeyamaAlignment(x, y, withScale);
}
}  // namespace

EvaluationResult evaluateTrajectories(
	const std::vector<TumPose>& ref, const std::vector<TumPose>& est, const EvaluationOptions& opts)
{
	EvaluationResult r;
	r.refPoses = ref.size();
	r.estPoses = est.size();
	r.association = associate(ref, est, opts.association);
	r.ref = toPoses(ref, r.association.refIndex);
	r.est = toPoses(est, r.association.estIndex);
	for (auto i : r.association.refIndex) r.stamps.push_back(ref[i].t);

	if (opts.planar)
	{
		for (auto& p : r.ref) p = projectToPlane(p);
		for (auto& p : r.est) p = projectToPlane(p);
	}
	if (opts.align || opts.correctScale)
	{
		Sim3 T = estimateAlignment(r.ref, r.est, opts.planar, opts.correctScale);
		if (!opts.align)
		{
			// Scale correction only (evo `-s` without `-a`): keep rotation and translation.
			const double s = T.scale;
			T = Sim3{};
			T.scale = s;
		}
		for (auto& p : r.est) p = applySimilarity(T, p);
		r.alignment = T;
	}

	r.apeErrors = apeTranslation(r.ref, r.est);
	r.apeTranslation = computeStatistics(r.apeErrors);
	r.apeRotationDeg = computeStatistics(apeRotationDeg(r.ref, r.est));
	r.rpePairs = rpePairs(r.est, opts.rpeDelta, opts.rpeUnit);
	r.rpeTranslation = computeStatistics(rpeTranslation(r.ref, r.est, r.rpePairs));
	r.rpeRotationDeg = computeStatistics(rpeRotationDeg(r.ref, r.est, r.rpePairs));
	r.rpeTranslationWorld = computeStatistics(rpeTranslationWorld(r.ref, r.est, r.rpePairs));
	return r;
}
}  // namespace spf::eval
