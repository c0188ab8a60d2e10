#include "libspf/io/RawlogFrameReader.h"

#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/serialization/CArchive.h>

#include <fstream>

#include "libspf/core/Error.h"

namespace spf
{
namespace
{
std::string firstLine(const std::string& s) { return s.substr(0, s.find('\n')); }
}  // namespace

RawlogFrameReader::RawlogFrameReader(const std::string& path) : m_path(path)
{
	if (!std::ifstream(path).good()) throw Error(path + ": cannot open rawlog");
	m_in = std::make_unique<mrpt::io::CFileGZInputStream>();
	if (!m_in->open(path)) throw Error(path + ": cannot open rawlog");
}

bool RawlogFrameReader::readObservation(mrpt::obs::CObservation::Ptr& obs)
{
	while (m_pending.empty())
	{
		if (m_eof) return false;
		// Objects are read one by one (not through CRawlog's helper, which treats any read error
		// as the end of the file): a clean end raises CExceptionEOF, while a file cut inside an
		// object or an unregistered class raises another exception, which is an error.
		mrpt::serialization::CSerializable::Ptr obj;
		try
		{
			auto arch = mrpt::serialization::archiveFrom(*m_in);
			obj = arch.ReadObject();
		}
		catch (const mrpt::serialization::CExceptionEOF&)
		{
			m_eof = true;
			return false;
		}
		catch (const std::exception& e)
		{
			throw Error(
				m_path + ": corrupt or truncated rawlog at entry " + std::to_string(m_entry) + ": " +
				firstLine(e.what()));
		}
		++m_entry;
		if (auto o = std::dynamic_pointer_cast<mrpt::obs::CObservation>(obj))
			m_pending.push_back(o);
		else if (auto sf = std::dynamic_pointer_cast<mrpt::obs::CSensoryFrame>(obj))
			for (const auto& so : *sf) m_pending.push_back(so);
		else if (!std::dynamic_pointer_cast<mrpt::obs::CActionCollection>(obj))
			throw Error(
				m_path + ": entry " + std::to_string(m_entry - 1) + ": unexpected object of class " +
				obj->GetRuntimeClass()->className);
	}
	obs = m_pending.front();
	m_pending.pop_front();
	if (obs->timestamp == INVALID_TIMESTAMP)
		throw Error(
			m_path + ": entry " + std::to_string(m_entry) + ": observation '" + obs->sensorLabel +
			"' has no timestamp");
	return true;
}

bool RawlogFrameReader::next(RawlogFrame& frame)
{
	frame = RawlogFrame{};
	mrpt::obs::CObservation::Ptr obs;
	bool any = false;
	while (readObservation(obs))
	{
		if (any && obs->timestamp != frame.timestamp)
		{
			m_pending.push_front(obs);	// first observation of the next frame
			break;
		}
		any = true;
		frame.timestamp = obs->timestamp;
		if (auto s = std::dynamic_pointer_cast<mrpt::obs::CObservation2DRangeScan>(obs); s && !frame.scan)
			frame.scan = s;
		else if (auto o = std::dynamic_pointer_cast<mrpt::obs::CObservationOdometry>(obs); o && !frame.odometry)
			frame.odometry = o;
		else if (auto g = std::dynamic_pointer_cast<mrpt::obs::CObservationGPS>(obs); g && !frame.gps)
			frame.gps = g;
		else if (auto c = std::dynamic_pointer_cast<mrpt::obs::CObservation3DRangeScan>(obs); c && !frame.camera)
			frame.camera = c;
		else
			frame.others.push_back(obs);
	}
	return any;
}

std::vector<RawlogFrame> readRawlogFrames(const std::string& path)
{
	RawlogFrameReader reader(path);
	std::vector<RawlogFrame> frames;
	RawlogFrame f;
	while (reader.next(f)) frames.push_back(f);
	return frames;
}
}  // namespace spf
