#include "libspf/io/RawlogFrameReader.h"

#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/serialization/CArchive.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <new>

#include "libspf/core/Error.h"
#include "libspf/core/ExceptionText.h"
#include "libspf/io/RawlogLayout.h"
#include "libspf/obs/GpsFix.h"

namespace spf
{
namespace
{

// Odometry is a dead-reckoned pose in metres: a robot never drives 1000 km in one recording.
constexpr double kMaxOdometryM = 1e6;
// Ellipsoidal heights anywhere a vineyard can be.
constexpr double kMinHeightM = -1000, kMaxHeightM = 10000;

std::string odometryProblem(const mrpt::obs::CObservationOdometry& o)
{
	const auto& p = o.odometry;
	if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.phi())) return "non-finite odometry pose";
	if (std::abs(p.x()) > kMaxOdometryM || std::abs(p.y()) > kMaxOdometryM)
		return "odometry pose beyond 1000 km (" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ")";
	return {};
}

std::string geodeticProblem(const mrpt::obs::CObservationGPS& g)
{
	const auto fix = readGpsFix(g, 1.0);
	if (!fix) return {};  // no fix: nothing the localiser would use
	const auto& p = fix->position;
	if (!std::isfinite(p.lat_deg) || std::abs(p.lat_deg) > 90) return "GPS latitude " + std::to_string(p.lat_deg);
	if (!std::isfinite(p.lon_deg) || std::abs(p.lon_deg) > 180) return "GPS longitude " + std::to_string(p.lon_deg);
	if (!std::isfinite(p.height_m) || p.height_m < kMinHeightM || p.height_m > kMaxHeightM)
		return "GPS height " + std::to_string(p.height_m) + " m";
	if (!std::isfinite(fix->sigma_m) || !(fix->sigma_m > 0)) return "GPS sigma " + std::to_string(fix->sigma_m);
	return {};
}
std::string fixed(double v, int digits)
{
	char buf[64];
	std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
	return buf;
}
}  // namespace

std::string RawlogFrameReader::gpsProblem(const mrpt::obs::CObservationGPS& g) const
{
	if (auto problem = geodeticProblem(g); !problem.empty() || !m_gpsRegion) return problem;
	const auto fix = readGpsFix(g, 1.0);
	if (!fix) return {};
	const auto& r = *m_gpsRegion;
	const auto p = r.origin.toLocal(fix->position);
	const double dx = std::max({r.xmin - p.x, 0.0, p.x - r.xmax}), dy = std::max({r.ymin - p.y, 0.0, p.y - r.ymax});
	const double off = std::hypot(dx, dy);
	if (!(off <= kMaxGpsOffMapM))
	{
		// The distance along the Earth's surface from the map's origin, for the message.
		constexpr double kEarthRadiusM = 6371e3;
		const double chord = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
		const double arc = 2 * kEarthRadiusM * std::asin(std::min(1.0, chord / (2 * kEarthRadiusM)));
		return "GPS fix (lat " + fixed(fix->position.lat_deg, 7) + ", lon " + fixed(fix->position.lon_deg, 7) + ") " +
			   fixed(arc / 1000, 1) + " km from the map's origin, more than " + fixed(kMaxGpsOffMapM / 1000, 0) +
			   " km outside the map's extent (beyond a GPS receiver's gross error)";
	}
	return {};
}

RawlogFrameReader::RawlogFrameReader(const std::string& path, bool strict) : m_path(path), m_strict(strict)
{
	if (!std::ifstream(path).good()) throw Error(path + ": cannot open rawlog");
	try
	{
		m_in = std::make_unique<CCheckedInputStream>(path, checkRawlogLayout);
	}
	catch (const Error&)
	{
		throw;
	}
	catch (const std::exception& e)
	{
		throw Error(path + ": cannot read rawlog: " + exceptionText(e));
	}
}

bool RawlogFrameReader::readObservation(mrpt::obs::CObservation::Ptr& obs)
{
	while (m_pending.empty())
	{
		if (m_eof) return false;
		// Objects are read one by one (not through CRawlog's helper, which treats any read error
		// as the end of the file). The stream knows where each object started and how many bytes
		// the file has: an end-of-file inside an object is a truncation, a length field asking
		// for more than the file holds is refused before MRPT allocates for it.
		mrpt::serialization::CSerializable::Ptr obj;
		const auto start = m_in->getPosition();
		try
		{
			auto arch = mrpt::serialization::archiveFrom(*m_in);
			obj = arch.ReadObject();
		}
		catch (const std::exception& e)
		{
			const auto pos = m_in->getPosition();
			const auto size = m_in->getTotalBytesCount();
			m_eof = true;
			if (pos == start && pos == size) return false;	// clean end between two objects
			const std::string where =
				m_path + ": entry " + std::to_string(m_entry) + " (byte " + std::to_string(start) + " of " +
				std::to_string(size) + ")";
			if (m_in->defectReached()) throw Error(where + ": " + m_in->defect()->what);
			if (pos >= size)
			{
				m_truncatedAt = "rawlog truncated: the file ends inside entry " + std::to_string(m_entry) + " (byte " +
								std::to_string(start) + " of " + std::to_string(size) + ")";
				if (m_strict)
					throw Error(m_path + ": " + m_truncatedAt + ", after " + std::to_string(m_frames) + " complete frames");
				return false;
			}
			throw Error(where + ": corrupt rawlog: " + exceptionText(e));
		}
		++m_entry;
		if (auto o = std::dynamic_pointer_cast<mrpt::obs::CObservation>(obj))
			m_pending.push_back({o, m_entry - 1});
		else if (auto sf = std::dynamic_pointer_cast<mrpt::obs::CSensoryFrame>(obj))
			for (const auto& so : *sf) m_pending.push_back({so, m_entry - 1});
		else if (!obj || !std::dynamic_pointer_cast<mrpt::obs::CActionCollection>(obj))
			throw Error(
				m_path + ": entry " + std::to_string(m_entry - 1) + ": unexpected object of class " +
				(obj ? obj->GetRuntimeClass()->className : "nullptr"));
	}
	obs = m_pending.front().first;
	m_obsEntry = m_pending.front().second;
	m_pending.pop_front();
	if (!obs)
		throw Error(m_path + ": entry " + std::to_string(m_obsEntry) + ": empty observation in a sensory frame");
	if (obs->timestamp == INVALID_TIMESTAMP)
		throw Error(
			m_path + ": entry " + std::to_string(m_obsEntry) + ": observation '" + obs->sensorLabel +
			"' has no timestamp");
	return true;
}

void RawlogFrameReader::reject(std::size_t& count, const std::string& problem)
{
	++count;
	if (m_rejected.first.empty())
		m_rejected.first = m_path + ": entry " + std::to_string(m_obsEntry) + ": " + problem;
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
			m_pending.push_front({obs, m_obsEntry});  // first observation of the next frame
			break;
		}
		any = true;
		frame.timestamp = obs->timestamp;
		if (auto s = std::dynamic_pointer_cast<mrpt::obs::CObservation2DRangeScan>(obs); s && !frame.scan)
			frame.scan = s;
		else if (auto o = std::dynamic_pointer_cast<mrpt::obs::CObservationOdometry>(obs); o && !frame.odometry)
		{
			if (const auto problem = odometryProblem(*o); problem.empty()) frame.odometry = o;
			else reject(m_rejected.odometry, problem);
		}
		else if (auto g = std::dynamic_pointer_cast<mrpt::obs::CObservationGPS>(obs); g && !frame.gps)
		{
			if (const auto problem = gpsProblem(*g); problem.empty()) frame.gps = g;
			else reject(m_rejected.gps, problem);
		}
		else if (auto c = std::dynamic_pointer_cast<mrpt::obs::CObservation3DRangeScan>(obs); c && !frame.camera)
			frame.camera = c;
		else
			frame.others.push_back(obs);
	}
	if (any) frame.index = m_frames++;
	// The frame the file ended in is returned with what it has; the count includes it.
	if (!m_truncatedAt.empty() && !m_truncation)
		m_truncation = m_truncatedAt + ", after " + std::to_string(m_frames) + " frames";
	return any;
}

std::vector<std::string> RawlogFrameReader::warnings() const
{
	std::vector<std::string> w;
	if (m_truncation) w.push_back(m_path + ": " + *m_truncation);
	if (m_rejected.odometry || m_rejected.gps)
		w.push_back(
			m_path + ": rejected " + std::to_string(m_rejected.odometry) + " odometry and " +
			std::to_string(m_rejected.gps) + " GPS observations with invalid values (first: " + m_rejected.first + ")");
	return w;
}

std::vector<RawlogFrame> readRawlogFrames(const std::string& path, bool strict)
{
	RawlogFrameReader reader(path, strict);
	std::vector<RawlogFrame> frames;
	RawlogFrame f;
	while (reader.next(f)) frames.push_back(f);
	for (const auto& w : reader.warnings()) std::fprintf(stderr, "warning: %s\n", w.c_str());
	return frames;
}
}  // namespace spf
