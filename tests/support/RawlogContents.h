#pragma once
// Reads a rawlog back with MRPT's own reader, as the localiser and the stock tools do.

#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/obs/CObservation.h>
#include <mrpt/obs/CRawlog.h>
#include <mrpt/serialization/CArchive.h>

#include <string>
#include <vector>

namespace spf::test
{
inline std::vector<mrpt::obs::CObservation::Ptr> readRawlogObservations(const std::string& path)
{
	mrpt::io::CFileGZInputStream in(path);
	auto arch = mrpt::serialization::archiveFrom(in);
	std::vector<mrpt::obs::CObservation::Ptr> out;
	mrpt::obs::CActionCollection::Ptr actions;
	mrpt::obs::CSensoryFrame::Ptr sf;
	mrpt::obs::CObservation::Ptr obs;
	std::size_t entry = 0;
	while (mrpt::obs::CRawlog::getActionObservationPairOrObservation(arch, actions, sf, obs, entry))
	{
		if (obs) out.push_back(obs);
		obs.reset();
	}
	return out;
}
}  // namespace spf::test
