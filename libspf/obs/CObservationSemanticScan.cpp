#include "libspf/obs/CObservationSemanticScan.h"

#include <mrpt/serialization/CArchive.h>

#include <iomanip>

#include "libspf/core/Error.h"

IMPLEMENTS_SERIALIZABLE(CObservationSemanticScan, mrpt::obs::CObservation, spf)

namespace spf
{
namespace
{
// A corrupt count must not make us allocate gigabytes before the read fails.
constexpr std::uint32_t kMaxBeams = 10'000'000;
constexpr std::uint32_t kMaxLabel = 4096;
}

std::array<std::size_t, kNumClasses> CObservationSemanticScan::beamCountByClass() const
{
	std::array<std::size_t, kNumClasses> n{};
	for (const SemanticBeam& b : beams) ++n[classIndex(b.cls)];
	return n;
}

uint8_t CObservationSemanticScan::serializeGetVersion() const { return 1; }

void CObservationSemanticScan::serializeTo(mrpt::serialization::CArchive& out) const
{
	out << timestamp << sensorLabel << sensorPose << maxRange;
	out.WriteAs<uint32_t>(beams.size());
	for (const SemanticBeam& b : beams)
		out << b.range << b.bearing << static_cast<uint8_t>(b.cls);
	out << hasGps << gps.lat_deg << gps.lon_deg << gps.height_m << gpsSigma;
	out.WriteAs<uint32_t>(landmarks.size());
	for (const SemanticLandmark& l : landmarks) out << l.x << l.y << static_cast<uint8_t>(l.cls);
}

void CObservationSemanticScan::serializeFrom(mrpt::serialization::CArchive& in, uint8_t version)
{
	switch (version)
	{
		case 0:
		case 1:
		{
			in >> timestamp;
			// The label's length is checked before the string is sized (MRPT's operator>> would
			// allocate whatever the file says).
			const auto labelLength = in.ReadAs<uint32_t>();
			if (labelLength > kMaxLabel)
				throw Error("CObservationSemanticScan: corrupt sensor label length " + std::to_string(labelLength));
			sensorLabel.assign(labelLength, '\0');
			if (labelLength && in.ReadBuffer(sensorLabel.data(), labelLength) != labelLength)
				throw Error("CObservationSemanticScan: truncated sensor label");
			in >> sensorPose >> maxRange;
			const auto n = in.ReadAs<uint32_t>();
			if (n > kMaxBeams)
				throw Error("CObservationSemanticScan: corrupt beam count " + std::to_string(n));
			beams.resize(n);
			for (uint32_t i = 0; i < n; ++i)
			{
				SemanticBeam& b = beams[i];
				uint8_t cls = 0;
				in >> b.range >> b.bearing >> cls;
				if (cls >= kNumClasses)
					throw Error("CObservationSemanticScan: beam " + std::to_string(i) +
								" has unknown class " + std::to_string(int(cls)));
				b.cls = static_cast<LandmarkClass>(cls);
			}
			in >> hasGps >> gps.lat_deg >> gps.lon_deg >> gps.height_m >> gpsSigma;
			landmarks.clear();
			if (version >= 1)
			{
				const auto m = in.ReadAs<uint32_t>();
				if (m > kMaxBeams)
					throw Error("CObservationSemanticScan: corrupt landmark count " + std::to_string(m));
				landmarks.resize(m);
				for (uint32_t i = 0; i < m; ++i)
				{
					uint8_t cls = 0;
					in >> landmarks[i].x >> landmarks[i].y >> cls;
					if (cls >= kNumClasses)
						throw Error("CObservationSemanticScan: landmark " + std::to_string(i) +
									" has unknown class " + std::to_string(int(cls)));
					landmarks[i].cls = static_cast<LandmarkClass>(cls);
				}
			}
			break;
		}
		default: MRPT_THROW_UNKNOWN_SERIALIZATION_VERSION(version);
	}
}

void CObservationSemanticScan::getDescriptionAsText(std::ostream& o) const
{
	CObservation::getDescriptionAsText(o);
	const auto n = beamCountByClass();
	o << "Semantic scan: " << beams.size() << " beams within " << maxRange << " m ("
	  << n[classIndex(LandmarkClass::Pole)] << " pole, " << n[classIndex(LandmarkClass::Trunk)]
	  << " trunk, " << n[classIndex(LandmarkClass::Background)] << " background)\n";
	o << "Sensor pose on the robot: " << sensorPose << "\n";
	if (hasGps)
		o << "GPS fix: lat " << std::setprecision(10) << gps.lat_deg << " deg, lon " << gps.lon_deg
		  << " deg, height " << std::setprecision(6) << gps.height_m << " m, sigma " << gpsSigma
		  << " m\n";
	else
		o << "GPS fix: none\n";
}
}  // namespace spf
