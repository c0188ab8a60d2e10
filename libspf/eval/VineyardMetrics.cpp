#include "libspf/eval/VineyardMetrics.h"

#include <cmath>
#include <string>

#include "libspf/core/Error.h"

namespace spf::eval
{
namespace
{
ErrorStatistics statisticsOrEmpty(const std::vector<double>& e)
{
	return e.empty() ? ErrorStatistics{} : computeStatistics(e);
}
}  // namespace

VineyardMetrics computeVineyardMetrics(
	const VineyardLayout& layout, const std::vector<Eigen::Vector2d>& gt, const std::vector<Eigen::Vector2d>& est,
	const VineyardMetricsOptions& opts)
{
	if (gt.size() != est.size())
		throw Error(
			"vineyard metrics: ground truth and estimate differ in size (" + std::to_string(gt.size()) + " vs " +
			std::to_string(est.size()) + ")");
	if (gt.empty()) throw Error("vineyard metrics: no poses");
	const std::size_t n = gt.size();

	VineyardMetrics m;
	m.poses = n;
	std::size_t rowCorrect = 0, corridorCorrect = 0;
	std::vector<double> crossRow, crossCorridor, toCentre, apeIn, apeHead;
	std::vector<bool> wrong(n, false);
	for (std::size_t i = 0; i < n; ++i)
	{
		const std::size_t gtRow = layout.nearestRow(gt[i]);
		if (layout.nearestRow(est[i]) == gtRow) ++rowCorrect;
		crossRow.push_back(std::abs(layout.signedOffset(gtRow, est[i])));

		const std::size_t cg = layout.corridor(gt[i]), ce = layout.corridor(est[i]);
		const bool head = layout.beyondRowEnds(cg, gt[i], opts.headlandMargin);
		m.gtCorridor.push_back(cg);
		m.estCorridor.push_back(ce);
		m.headland.push_back(head);
		const double err = (est[i] - gt[i]).norm();
		if (head)
		{
			++m.headlandPoses;
			apeHead.push_back(err);
			continue;
		}
		++m.inRowPoses;
		apeIn.push_back(err);
		if (ce == cg)
			++corridorCorrect;
		else
			wrong[i] = true;
		const double oe = layout.centreLineOffset(cg, est[i]), og = layout.centreLineOffset(cg, gt[i]);
		crossCorridor.push_back(std::abs(oe - og));
		toCentre.push_back(std::abs(oe));
	}

	m.rowCorrectFraction = static_cast<double>(rowCorrect) / static_cast<double>(n);
	m.crossTrackToRowLine = computeStatistics(crossRow);
	m.corridorCorrectFraction = m.inRowPoses ? static_cast<double>(corridorCorrect) / m.inRowPoses : 0.0;
	m.crossTrackError = statisticsOrEmpty(crossCorridor);
	m.estimateToCentreLine = statisticsOrEmpty(toCentre);
	if (!apeIn.empty()) m.apeInRows = computeStatistics(apeIn);
	if (!apeHead.empty()) m.apeHeadland = computeStatistics(apeHead);

	// Episodes: maximal runs of consecutive wrong poses (a headland or correct pose ends a run).
	// Each wrong pose owns half of the GT path to each neighbour, so a run's length is the path
	// driven while wrong, and a single wrong pose still counts its share.
	for (std::size_t i = 0; i < n; ++i)
	{
		if (!wrong[i]) continue;
		++m.wrongCorridorPoses;
		if (i == 0 || !wrong[i - 1]) ++m.wrongCorridorEpisodes;
		if (i > 0) m.wrongCorridorLength += 0.5 * (gt[i] - gt[i - 1]).norm();
		if (i + 1 < n) m.wrongCorridorLength += 0.5 * (gt[i + 1] - gt[i]).norm();
	}
	return m;
}
}  // namespace spf::eval
