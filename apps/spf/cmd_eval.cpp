// `spf eval`: APE / RPE of an estimated trajectory against a reference, computed as evo 1.38.1
// does (so the numbers compare with published ones), plus planar and world-frame variants.

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>

#include "CliRange.h"
#include "CommandRegistry.h"
#include "MapInput.h"
#include "libspf/core/Error.h"
#include "libspf/core/AtomicFile.h"
#include "libspf/eval/Recovery.h"
#include "libspf/eval/TrajectoryEvaluation.h"
#include "libspf/eval/VineyardMetrics.h"
#include "libspf/io/TumTrajectory.h"

namespace
{
using namespace spf::eval;
using spf::VineyardLayout;

struct EvalArgs
{
	std::string ref, est, map, surveyConfig, json, csv;
	double headlandMargin = 0.0;
	bool align = false, correctScale = false, planar = false;
	double tMaxDiff = 0.01, tOffset = 0.0;
	double rpeDelta = 1;
	std::string deltaUnit = "f";
	std::optional<double> recoveryFrom;
	double recoveryTolerance = 0.5, recoveryHold = 3.0;
};

nlohmann::json toJson(const ErrorStatistics& s)
{
	return {{"n", s.count}, {"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median}, {"std", s.std},
			{"min", s.min}, {"max", s.max}, {"sse", s.sse}};
}

void printRow(const char* name, const ErrorStatistics& s)
{
	std::printf(
		"%-30s %6zu %9.4f %9.4f %9.4f %9.4f %9.4f %9.4f %12.4f\n", name, s.count, s.rmse, s.mean, s.median, s.std,
		s.min, s.max, s.sse);
}

nlohmann::json vineyardJson(const VineyardMetrics& v)
{
	nlohmann::json j = {
		{"poses", v.poses},
		{"in_row_poses", v.inRowPoses},
		{"headland_poses", v.headlandPoses},
		{"published",
		 {{"row_correct_fraction", v.rowCorrectFraction}, {"cross_track_to_row_line_m", toJson(v.crossTrackToRowLine)}}},
		{"corridor",
		 {{"correct_fraction", v.corridorCorrectFraction},
		  {"cross_track_error_m", toJson(v.crossTrackError)},
		  {"estimate_to_centre_line_m", toJson(v.estimateToCentreLine)},
		  {"wrong_poses", v.wrongCorridorPoses},
		  {"wrong_episodes", v.wrongCorridorEpisodes},
		  {"wrong_length_m", v.wrongCorridorLength}}}};
	if (v.apeInRows) j["ape_in_rows_m"] = toJson(*v.apeInRows);
	if (v.apeHeadland) j["ape_headland_m"] = toJson(*v.apeHeadland);
	return j;
}

void printVineyard(const VineyardMetrics& v, std::size_t rows)
{
	std::printf("\nvineyard (%zu rows, %zu corridors incl. the 2 outer ones)\n", rows, rows + 1);
	std::printf(
		"  poses: %zu in rows, %zu in headlands (reported apart)\n", v.inRowPoses, v.headlandPoses);
	std::printf(
		"  published (all poses): row correct %.3f, cross-track to nearest row line mean %.3f m, rmse %.3f m\n",
		v.rowCorrectFraction, v.crossTrackToRowLine.mean, v.crossTrackToRowLine.rmse);
	if (v.inRowPoses)
	{
		std::printf(
			"  corridor (in-row poses): correct %.3f, cross-track error mean %.3f m, rmse %.3f m, max %.3f m\n",
			v.corridorCorrectFraction, v.crossTrackError.mean, v.crossTrackError.rmse, v.crossTrackError.max);
		std::printf(
			"  wrong corridor: %zu episodes, %zu poses, %.2f m of path\n", v.wrongCorridorEpisodes,
			v.wrongCorridorPoses, v.wrongCorridorLength);
	}
	if (v.apeInRows) std::printf("  APE in rows      rmse %.4f m (n %zu)\n", v.apeInRows->rmse, v.apeInRows->count);
	if (v.apeHeadland)
		std::printf("  APE in headlands rmse %.4f m (n %zu)\n", v.apeHeadland->rmse, v.apeHeadland->count);
}

void writeCsv(const std::string& path, const EvaluationResult& r, const VineyardMetrics* v)
{
	spf::AtomicFile file(path);
	std::ostream& out = file.stream();
	out << "t,ref_x,ref_y,ref_z,est_x,est_y,est_z,ape_m";
	if (v) out << ",gt_corridor,est_corridor,headland";
	out << "\n";
	char buf[256];
	for (std::size_t i = 0; i < r.ref.size(); ++i)
	{
		const auto& p = r.ref[i].translation();
		const auto& q = r.est[i].translation();
		std::snprintf(
			buf, sizeof buf, "%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f", r.stamps[i], p.x(), p.y(), p.z(), q.x(), q.y(),
			q.z(), r.apeErrors[i]);
		out << buf;
		if (v) out << "," << v->gtCorridor[i] << "," << v->estCorridor[i] << "," << (v->headland[i] ? 1 : 0);
		out << "\n";
	}
	file.commit();
}

std::string alignmentName(const EvalArgs& a)
{
	if (!a.align) return a.correctScale ? "scale only" : "none";
	if (a.planar) return a.correctScale ? "Sim(2) Umeyama (xy)" : "SE(2) Umeyama (xy)";
	return a.correctScale ? "Sim(3) Umeyama" : "SE(3) Umeyama";
}

EvaluationOptions evaluationOptions(const EvalArgs& a)
{
	EvaluationOptions opts;
	opts.association.tMaxDiff = a.tMaxDiff;
	opts.association.tOffset = a.tOffset;
	opts.align = a.align;
	opts.correctScale = a.correctScale;
	opts.planar = a.planar;
	opts.rpeDelta = a.rpeDelta;
	if (a.deltaUnit == "f")
		opts.rpeUnit = DeltaUnit::Frames;
	else if (a.deltaUnit == "m")
		opts.rpeUnit = DeltaUnit::Meters;
	else
		throw spf::Error("--delta-unit must be 'f' (frames) or 'm' (metres), not '" + a.deltaUnit + "'");
	if (opts.rpeUnit == DeltaUnit::Frames && a.rpeDelta != std::floor(a.rpeDelta))
		throw spf::Error("--rpe-delta: " + std::to_string(a.rpeDelta) + " frames is not a whole number");
	return opts;
}

std::vector<spf::TumPose> readPoses(const std::string& path)
{
	auto poses = spf::readTum(path);
	if (poses.empty()) throw spf::Error(path + ": no poses");
	return poses;
}

void printEvaluation(const EvalArgs& a, const EvaluationResult& r)
{
	std::printf("reference : %s (%zu poses)\n", a.ref.c_str(), r.refPoses);
	std::printf("estimate  : %s (%zu poses)\n", a.est.c_str(), r.estPoses);
	std::printf(
		"associated: %zu pairs (t_max_diff %g s, t_offset %g s, matched from the %s)\n", r.association.size(),
		a.tMaxDiff, a.tOffset, r.association.estimateIsShort ? "estimate" : "reference");
	std::printf("mode      : %s, alignment %s\n", a.planar ? "planar (xy)" : "3D", alignmentName(a).c_str());
	if (r.alignment)
	{
		const auto& T = *r.alignment;
		std::printf(
			"alignment : yaw %.4f deg, t (%.4f, %.4f, %.4f) m, scale %.6f\n",
			std::atan2(T.R(1, 0), T.R(0, 0)) * 180 / M_PI, T.t.x(), T.t.y(), T.t.z(), T.scale);
	}
	std::printf(
		"\n%-30s %6s %9s %9s %9s %9s %9s %9s %12s\n", "metric", "n", "rmse", "mean", "median", "std", "min", "max",
		"sse");
	printRow("APE translation [m]", r.apeTranslation);
	printRow("APE rotation [deg]", r.apeRotationDeg);
	printRow("RPE translation [m]", r.rpeTranslation);
	printRow("RPE rotation [deg]", r.rpeRotationDeg);
	printRow("RPE world-frame trans. [m]", r.rpeTranslationWorld);
	std::printf("RPE pairs: %zu, delta %g %s\n", r.rpePairs.size(), a.rpeDelta, a.deltaUnit == "f" ? "frames" : "m");
}

/** The recovery after --recovery-from (with the vineyard metrics, in the right corridor too). */
RecoveryResult recoveryOf(const EvalArgs& a, double refStart, const EvaluationResult& r,
	const std::vector<Eigen::Vector2d>& gtXy, const std::vector<Eigen::Vector2d>& estXy,
	const std::optional<VineyardMetrics>& vineyard)
{
	std::vector<bool> corridorOk;
	if (vineyard)
		for (std::size_t i = 0; i < r.ref.size(); ++i)
			corridorOk.push_back(vineyard->headland[i] || vineyard->gtCorridor[i] == vineyard->estCorridor[i]);
	RecoveryOptions ro;
	ro.fromS = refStart + *a.recoveryFrom;	// relative to the reference's first pose
	ro.tolerance = a.recoveryTolerance;
	ro.holdS = a.recoveryHold;
	const RecoveryResult recovery = measureRecovery(r.stamps, gtXy, estXy, corridorOk, ro);
	std::printf("\nrecovery from t0 + %g s (error <= %g m%s for %g s):", *a.recoveryFrom, ro.tolerance,
		vineyard ? " and right corridor" : "", ro.holdS);
	if (recovery.distance)
		std::printf(" after %.2f m of travel (%.1f s)\n", *recovery.distance, *recovery.time);
	else
		std::printf(" not recovered in the remaining %.2f m\n", recovery.pathAfterStart);
	return recovery;
}

nlohmann::json evaluationJson(const EvalArgs& a, const EvaluationResult& r,
	const std::optional<VineyardMetrics>& vineyard, const std::optional<RecoveryResult>& recovery)
{
	nlohmann::json j;
	j["reference"] = {{"file", a.ref}, {"poses", r.refPoses}};
	j["estimate"] = {{"file", a.est}, {"poses", r.estPoses}};
	j["association"] = {
		{"pairs", r.association.size()},
		{"t_max_diff", a.tMaxDiff},
		{"t_offset", a.tOffset},
		{"matched_from", r.association.estimateIsShort ? "estimate" : "reference"}};
	j["planar"] = a.planar;
	j["alignment"] = {{"method", alignmentName(a)}};
	if (r.alignment)
	{
		const auto& T = *r.alignment;
		j["alignment"]["rotation"] = {
			{T.R(0, 0), T.R(0, 1), T.R(0, 2)}, {T.R(1, 0), T.R(1, 1), T.R(1, 2)}, {T.R(2, 0), T.R(2, 1), T.R(2, 2)}};
		j["alignment"]["translation"] = {T.t.x(), T.t.y(), T.t.z()};
		j["alignment"]["scale"] = T.scale;
	}
	j["ape"] = {{"translation_m", toJson(r.apeTranslation)}, {"rotation_deg", toJson(r.apeRotationDeg)}};
	j["rpe"] = {
		{"delta", a.rpeDelta},
		{"delta_unit", a.deltaUnit == "f" ? "frames" : "m"},
		{"pairs", r.rpePairs.size()},
		{"translation_m", toJson(r.rpeTranslation)},
		{"rotation_deg", toJson(r.rpeRotationDeg)},
		{"translation_world_m", toJson(r.rpeTranslationWorld)}};
	if (vineyard)
	{
		j["vineyard"] = vineyardJson(*vineyard);
		j["vineyard"]["map"] = a.map;
		j["vineyard"]["headland_margin_m"] = a.headlandMargin;
	}
	if (recovery)
	{
		j["recovery"] = {{"from_s", *a.recoveryFrom}, {"tolerance_m", a.recoveryTolerance},
			{"hold_s", a.recoveryHold}, {"corridor_checked", vineyard.has_value()},
			{"path_after_start_m", recovery->pathAfterStart}};
		j["recovery"]["distance_m"] = recovery->distance ? nlohmann::json(*recovery->distance) : nlohmann::json();
		j["recovery"]["time_s"] = recovery->time ? nlohmann::json(*recovery->time) : nlohmann::json();
	}
	return j;
}

void runEval(const EvalArgs& a)
{
	const EvaluationOptions opts = evaluationOptions(a);
	const auto ref = readPoses(a.ref);
	const auto est = readPoses(a.est);
	const EvaluationResult r = evaluateTrajectories(ref, est, opts);
	printEvaluation(a, r);

	const std::vector<Eigen::Vector2d> gtXy = planarPositions(r.ref), estXy = planarPositions(r.est);
	std::optional<VineyardMetrics> vineyard;
	if (!a.map.empty())
	{
		const VineyardLayout layout(spf::cli::loadMapInput(a.map, a.surveyConfig));
		VineyardMetricsOptions vo;
		vo.headlandMargin = a.headlandMargin;
		vineyard = computeVineyardMetrics(layout, gtXy, estXy, vo);
		printVineyard(*vineyard, layout.rows().size());
	}
	std::optional<RecoveryResult> recovery;
	if (a.recoveryFrom) recovery = recoveryOf(a, ref.front().t, r, gtXy, estXy, vineyard);
	if (!a.csv.empty())
	{
		writeCsv(a.csv, r, vineyard ? &*vineyard : nullptr);
		std::printf("written: %s\n", a.csv.c_str());
	}
	if (!a.json.empty())
	{
		const nlohmann::json j = evaluationJson(a, r, vineyard, recovery);
		spf::writeFileAtomically(a.json, j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
		std::printf("written: %s\n", a.json.c_str());
	}
}

void setupEvalCommand(CLI::App& app)
{
	auto args = std::make_shared<EvalArgs>();
	auto* cmd = app.add_subcommand(
		"eval", "APE and RPE of an estimated trajectory against a reference (evo 1.38.1 definitions)");
	cmd->add_option("--ref", args->ref, "reference (ground-truth) trajectory, TUM")->required();
	cmd->add_option("--est", args->est, "estimated trajectory, TUM")->required();
	cmd->add_flag("--align,-a", args->align, "Umeyama alignment of the estimate onto the reference (evo -a)");
	cmd->add_flag("--correct-scale,-s", args->correctScale, "also estimate a scale (evo -s)");
	cmd->add_flag(
		"--planar", args->planar, "project both onto the xy plane; alignment becomes SE(2) (Sim(2) with -s)");
	cmd->add_option("--t-max-diff", args->tMaxDiff, "max timestamp difference for association [s]")
		->check(spf::cli::inRange(spf::NumericRange::closed(0, 3600)))
		->capture_default_str();
	cmd->add_option("--t-offset", args->tOffset, "time offset added to the estimate's stamps [s]")
		->check(spf::cli::inRange(spf::NumericRange::closed(-1e6, 1e6)))
		->capture_default_str();
	cmd->add_option("--rpe-delta", args->rpeDelta, "RPE delta (frames or metres, see --delta-unit)")
		->check(spf::cli::inRange(spf::NumericRange::leftOpen(0, 1e6)))
		->capture_default_str();
	cmd->add_option("--delta-unit,-u", args->deltaUnit, "RPE delta unit: f (frames) or m (metres)")->capture_default_str()
		->check(CLI::IsMember({"f", "m"}));
	cmd->add_option(
		"--map", args->map,
		"semantic wall map (spf map build) or vineyard survey: adds the row and corridor metrics");
	cmd->add_option("--survey-config", args->surveyConfig, "survey configuration YAML for --map (default: built-in)");
	cmd->add_option(
		   "--headland-margin", args->headlandMargin,
		   "GT poses farther than this beyond the row ends are headland poses [m]")
		->check(spf::cli::inRange(spf::NumericRange::closed(0, 1000)))
		->capture_default_str();
	cmd->add_option("--recovery-from", args->recoveryFrom,
		"recovery: GT path length from this instant (s after the reference's first pose) until the estimate is "
		"within --recovery-tolerance (and, with --map, in the right corridor) for --recovery-hold s")
		->check(spf::cli::inRange(spf::NumericRange::closed(-1e6, 1e6)));
	cmd->add_option("--recovery-tolerance", args->recoveryTolerance, "[m] see --recovery-from")
		->check(spf::cli::inRange(spf::NumericRange::leftOpen(0, 1000)))
		->capture_default_str();
	cmd->add_option("--recovery-hold", args->recoveryHold, "[s] see --recovery-from")
		->check(spf::cli::inRange(spf::NumericRange::closed(0, 1e6)))
		->capture_default_str();
	cmd->add_option("--json", args->json, "write all results to this JSON file");
	cmd->add_option("--csv", args->csv, "write per-pose errors (and corridors with --map) to this CSV file");
	cmd->callback([args] { runEval(*args); });
}
}  // namespace

SPF_REGISTER_COMMANDS(setupEvalCommand)
