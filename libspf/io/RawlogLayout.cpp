#include "libspf/io/RawlogLayout.h"

#include <mrpt/obs/CObservationIMU.h>

#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace spf
{
namespace
{
using namespace std::string_view_literals;

// Class headers as MRPT writes them (0x80 | name length, then the name); the version byte follows.
constexpr std::string_view k2DScan = "\xA2mrpt::obs::CObservation2DRangeScan"sv;
constexpr std::string_view k3DScan = "\xA2mrpt::obs::CObservation3DRangeScan"sv;
constexpr std::string_view kOdometry = "\x9Fmrpt::obs::CObservationOdometry"sv;
constexpr std::string_view kGps = "\x9Amrpt::obs::CObservationGPS"sv;
constexpr std::string_view kImu = "\x9Amrpt::obs::CObservationIMU"sv;
constexpr std::string_view kImage = "\x9Cmrpt::obs::CObservationImage"sv;
constexpr std::string_view kSensoryFrame = "\x98mrpt::obs::CSensoryFrame"sv;
constexpr std::string_view kActions = "\x9Cmrpt::obs::CActionCollection"sv;
constexpr std::string_view kMove2D = "\xA1mrpt::obs::CActionRobotMovement2D"sv;
constexpr std::string_view kMove3D = "\xA1mrpt::obs::CActionRobotMovement3D"sv;
const std::vector<std::string_view> kWalked = {k2DScan, k3DScan, kOdometry, kGps, kImu,
											   kImage, kSensoryFrame, kActions, kMove2D, kMove3D};

// The largest values a real recording has (a 2D LiDAR has a few thousand beams, a depth
// camera a few million pixels). A larger value that the file holds is read as it is; one
// that runs past the end of the file is refused.
constexpr std::uint64_t kMaxBeams = 1u << 20, kMaxString = 1u << 12, kMaxCount = 1u << 12;
constexpr std::uint64_t kMaxPixels = 1u << 26, kMaxImageBytes = 1u << 28;
// A 2D odometry action with the Thrun motion model is expanded into this many particles when
// it is read (MRPT's default is 300): the count is not followed by data, so a corrupt one
// cannot be compared with the file; more than this is refused.
constexpr std::uint32_t kMaxThrunParticles = 100000;
// A pose grid of an action: 4 million cells (e.g. 200 x 200 cells x 100 headings).
constexpr std::uint64_t kMaxGridCells = 1u << 22;
constexpr std::uint32_t kOdometryEstimate = 0, kGaussianModel = 0, kThrunModel = 1;  // CActionRobotMovement2D's enums
// GPS messages: NMEA GGA and NovAtel BESTPOS (mrpt::obs::gnss::gnss_message_type_t).
constexpr std::uint32_t kGgaType = 10, kBestPosType = 1042;
constexpr std::uint8_t kEndFlag = 0x88;
// CObservationIMU's fixed arrays: a presence flag and a value per field.
constexpr std::uint64_t kImuFields = mrpt::obs::COUNT_IMU_DATA_FIELDS;

// A class name from the file for a message: bytes outside printable ASCII as \xNN.
std::string printable(const std::string& name)
{
	std::string out;
	for (const unsigned char c : name)
	{
		if (c >= 0x20 && c < 0x7F)
			out += static_cast<char>(c);
		else
		{
			static const char* hex = "0123456789abcdef";
			out += "\\x";
			out += hex[c >> 4];
			out += hex[c & 15];
		}
	}
	return out;
}

// Saturating products and sums: a byte count that overflows is as impossible as the largest one.
std::uint64_t times(std::uint64_t a, std::uint64_t b)
{
	return (b != 0 && a > std::numeric_limits<std::uint64_t>::max() / b) ? std::numeric_limits<std::uint64_t>::max()
																		  : a * b;
}
std::uint64_t plus(std::uint64_t a, std::uint64_t b)
{
	return a > std::numeric_limits<std::uint64_t>::max() - b ? std::numeric_limits<std::uint64_t>::max() : a + b;
}

struct DataEnded
{
};	// the file ends inside an object: the reader reports the truncation
struct Lost
{
};	// not an object the walk knows: resume at the next one it knows
struct Refused
{
};	// the walk cannot follow the data: reading stops there

struct Header
{
	std::uint64_t start = 0, versionAt = 0;
	std::string name;
	std::uint8_t version = 0;
};

class Walker
{
   public:
	explicit Walker(CCheckCursor& c) : m_c(c) {}

	/** An object; inside a sensory frame (`within` "observation") or an action collection
	 * ("action") it must be of that kind: MRPT reads any object there and then dereferences it
	 * as one (a null pointer for another class). An entry of the file ("entry") must be an
	 * observation, a sensory frame or an action collection: MRPT would read any class (e.g. a
	 * camera model with its name's length) before the reader finds it unexpected. True if it
	 * was a sensory frame or an action collection (the walk is then at an entry again). */
	bool object(std::string_view within = {})
	{
		const Header h = header();
		const auto cls = shortName(h.name);
		const bool observation = cls.substr(0, 12) == "CObservation";
		const bool container = is(h, kSensoryFrame) || is(h, kActions);
		const bool ofKind = within == "observation" ? observation
							: within == "action"	? is(h, kMove2D) || is(h, kMove3D)
												: observation || container;
		if (!within.empty() && !ofKind)
			refuse(h.start, (within == "entry"		 ? std::string("an entry")
							 : within == "observation" ? std::string("sensory frame element")
													   : std::string("action collection element")) +
								" of class '" + printable(std::string(cls)) + "': not " +
								(within == "entry" ? "an observation, a sensory frame or an action collection"
												   : "an " + std::string(within)));
		if (is(h, k2DScan)) scan2D(h);
		else if (is(h, kOdometry)) odometry(h);
		else if (is(h, kGps)) gps(h);
		else if (is(h, k3DScan)) scan3D(h);
		else if (is(h, kImu)) imu(h);
		else if (is(h, kImage)) cameraImage(h);
		else if (is(h, kSensoryFrame) || is(h, kActions)) collection(h);
		else if (is(h, kMove2D)) move2D(h);
		else if (is(h, kMove3D)) move3D(h);
		else throw Lost{};
		end();
		return container;
	}

   private:
	// MRPT looks a class up by its name up to the first NUL byte, in full and, failing that,
	// by the part after the last "::" ("Xrpt::obs::CObservation2DRangeScan" is read as a 2D
	// scan): so does the walk.
	static std::string_view shortName(std::string_view name)
	{
		name = name.substr(0, name.find('\0'));
		const auto at = name.rfind("::");
		return at == std::string_view::npos ? name : name.substr(at + 2);
	}
	static bool is(const Header& h, std::string_view header) { return shortName(h.name) == shortName(header.substr(1)); }

	std::uint8_t u8()
	{
		std::uint8_t v = 0;
		if (!m_c.read(&v, 1)) throw DataEnded{};
		return v;
	}
	std::uint32_t u32()
	{
		std::uint32_t v = 0;  // MRPT streams are little endian, as is every target here
		if (!m_c.read(&v, 4)) throw DataEnded{};
		return v;
	}
	void skip(std::uint64_t n)
	{
		if (!m_c.skip(n)) throw DataEnded{};
	}
	void refuse(std::uint64_t at, const std::string& what)
	{
		m_c.refuse(at, what);
		throw Refused{};
	}
	/** A count of `unit`-byte items; returns it. */
	std::uint32_t count(const std::string& what, std::uint64_t unit, std::uint64_t plausible)
	{
		const auto at = m_c.position();
		const auto n = u32();
		m_c.claim(at, times(unit, n), n, plausible, what + " " + std::to_string(n));
		return n;
	}
	/** rows and cols (two uint32), then rows * cols * unit bytes; skips them. */
	void matrix(const std::string& what, std::uint64_t unit)
	{
		const auto at = m_c.position();
		const std::uint64_t rows = u32(), cols = u32();
		const auto pixels = times(rows, cols);
		m_c.claim(
			at, plus(4, times(pixels, unit)), pixels, kMaxPixels,
			what + " " + std::to_string(rows) + " x " + std::to_string(cols));
		skip(times(pixels, unit));
	}
	void string(const std::string& what) { skip(count(what + " length", 1, kMaxString)); }

	Header header()
	{
		Header h;
		h.start = m_c.position();
		const auto b = u8();
		// MRPT 2.5 writes 0x80 | the name's length; without that bit MRPT reads an old header
		// format (a 32-bit name length) that this check does not follow (fuzz_rawlog: a pose
		// member so written hid an odometry action's Thrun particle count).
		if (!(b & 0x80)) refuse(h.start, "object header in MRPT's old format (a 32-bit class name length)");
		h.name.resize(b & 0x7F);
		if (!m_c.read(h.name.data(), h.name.size())) throw DataEnded{};
		h.versionAt = m_c.position();
		h.version = u8();
		return h;
	}
	void version(const Header& h, std::uint8_t expected, std::string_view what)
	{
		if (h.version != expected)
			refuse(
				h.versionAt, std::string(what) + " in serialisation version " + std::to_string(h.version) +
								 ", not the version " + std::to_string(expected) + " of MRPT 2.5 that this reader checks");
	}
	void end()
	{
		if (u8() != kEndFlag) throw Lost{};	 // MRPT refuses the object there too
	}
	/** A member object read by its type (MRPT does not compare the class name). */
	void member(std::string_view what, std::uint8_t expectedVersion, std::uint64_t payload)
	{
		const Header h = header();
		version(h, expectedVersion, what);
		skip(payload);
		end();
	}
	void pose3D(std::string_view what) { member(what, 3, 12 * 8); }	  // translation and rotation matrix
	void pose2D(std::string_view what) { member(what, 1, 3 * 8); }

	void scan2D(const Header& h)
	{
		version(h, 7, "2D range scan");
		skip(4 + 1 + 4);  // aperture, rightToLeft, maxRange
		pose3D("2D range scan sensor pose");
		// Ranges (float) and validity flags (byte), stdError, timestamp, beamAperture.
		const auto n = count("2D range scan beam count", 5, kMaxBeams);
		skip(times(5, n) + 4 + 8 + 4);
		string("2D range scan sensor label");
		skip(8);  // deltaPitch
		if (u8()) skip(times(4, n));  // intensities
	}

	void odometry(const Header& h)
	{
		version(h, 2, "odometry");
		pose2D("odometry pose");
		string("odometry sensor label");
		skip(8);  // timestamp
		if (u8()) skip(2 * 4);	// encoder ticks
		if (u8()) skip(3 * 8);	// velocities
	}

	void gps(const Header& h)
	{
		version(h, 11, "GPS observation");
		skip(2 * 8);  // timestamps
		string("GPS sensor label");
		pose3D("GPS sensor pose");
		skip(1);  // has_satellite_timestamp
		const auto n = count("GPS message count", 8, kMaxCount);
		for (std::uint32_t i = 0; i < n; ++i)
		{
			const auto at = m_c.position();
			const auto type = u32();
			if (type != kGgaType && type != kBestPosType)
				refuse(
					at, "GPS message type " + std::to_string(type) +
							": this reader checks NMEA GGA (10) and NovAtel BESTPOS (1042) messages only");
			skip(count("GPS message length", 1, kMaxString));
		}
	}

	void image(std::string_view what)
	{
		const Header h = header();
		version(h, 9, what);
		if (u8())  // stored in an external file
		{
			string(std::string(what) + " file name");
		}
		else if (u8())	// colour: -width, -height, then the raw pixels (MRPT 2.5 writes no JPEG)
		{
			const auto at = m_c.position();
			const auto w = static_cast<std::int32_t>(u32()), hgt = static_cast<std::int32_t>(u32());
			if (w > 0 || hgt > 0) refuse(at, std::string(what) + ": JPEG-compressed colour image");
			const auto pixels = times(std::uint64_t(std::abs(std::int64_t(w))), std::uint64_t(std::abs(std::int64_t(hgt))));
			m_c.claim(at, plus(4, times(pixels, 3)), pixels, kMaxPixels, std::string(what) + " size " + std::to_string(-std::int64_t(w)) + " x " + std::to_string(-std::int64_t(hgt)));
			skip(times(pixels, 3));
		}
		else  // grey: width, height, origin, data length, depth, a flag, then the data
		{
			const auto at = m_c.position();
			const std::uint64_t w = u32(), hgt = u32();
			m_c.claim(at, plus(4 + 4 + 4 + 4 + 1, times(w, hgt)), times(w, hgt), kMaxPixels,
					  std::string(what) + " size " + std::to_string(w) + " x " + std::to_string(hgt));
			skip(4);
			const auto bytes = count(std::string(what) + " data length", 1, kMaxImageBytes);
			skip(4 + 1);
			skip(bytes);
		}
		end();
	}

	void camera(std::string_view what)
	{
		const Header h = header();
		version(h, 6, what);
		skip(104 + 2 * 4);	// intrinsics, distortion, focal length; nrows, ncols
		string(std::string(what) + " name");
		skip(1);
		end();
	}

	void scan3D(const Header& h)
	{
		version(h, 10, "3D range scan");
		skip(4);  // maxRange
		pose3D("3D range scan sensor pose");
		if (u8()) skip(times(16, count("3D range scan point count", 16, kMaxPixels)));	// x, y, z, two indices
		const bool range = u8();
		skip(4);  // rangeUnits
		if (range) matrix("3D range scan range image size", 2);
		if (u8()) image("3D range scan intensity image");
		if (u8()) image("3D range scan confidence image");
		camera("3D range scan depth camera");
		camera("3D range scan intensity camera");
		pose3D("3D range scan intensity camera pose");
		skip(4 + 8);  // stdError, timestamp
		string("3D range scan sensor label");
		skip(1);
		string("3D range scan points file name");
		skip(1);
		string("3D range scan range image file name");
		skip(2);  // range_is_depth, intensityImageChannel
		if (u8())  // pixel labels: a format byte, the bytes per pixel, the matrix, then the names
		{
			skip(1);
			const auto at = m_c.position();
			const auto bytes = u8();
			if (bytes != 1 && bytes != 2 && bytes != 4 && bytes != 8)
				refuse(at, "3D range scan pixel labels of " + std::to_string(bytes) + " bytes");
			matrix("3D range scan pixel label image size", bytes);
			for (int i = 0; i < 3; ++i) string("3D range scan pixel label type name");
			const auto n = count("3D range scan pixel label count", 8, kMaxCount);
			for (std::uint32_t i = 0; i < n; ++i)
			{
				skip(4);
				string("3D range scan pixel label name");
			}
		}
		const auto layers = u8();
		for (unsigned i = 0; i < layers; ++i)
		{
			string("3D range scan layer name");
			matrix("3D range scan layer size", 2);
		}
	}

	void imu(const Header& h)
	{
		version(h, 4, "IMU observation");
		pose3D("IMU sensor pose");
		skip(kImuFields + 8 + kImuFields * 8);  // presence flags, timestamp, values
		string("IMU sensor label");
	}

	void cameraImage(const Header& h)
	{
		version(h, 4, "image observation");
		pose3D("image observation camera pose");
		camera("image observation camera");
		image("image observation image");
		skip(8);  // timestamp
		string("image observation sensor label");
	}

	// The motion estimate of a 2D action: a polymorphic CPosePDF, read by its class name.
	void posePdf2D()
	{
		const Header h = header();
		const auto cls = shortName(h.name);
		if (cls == "CPosePDFGaussian")
		{
			version(h, 2, "odometry action pose estimate (CPosePDFGaussian)");
			pose2D("odometry action pose estimate mean");
			skip(6 * 8);  // covariance, upper triangle
		}
		else if (cls == "CPosePDFGaussianInf")
		{
			version(h, 0, "odometry action pose estimate (CPosePDFGaussianInf)");
			skip(3 * 8 + 6 * 8);  // mean, inverse covariance
		}
		else if (cls == "CPosePDFParticles")
		{
			version(h, 1, "odometry action pose estimate (CPosePDFParticles)");
			skip(times(32, count("odometry action pose estimate particle count", 32, kMaxCount)));  // log-weight, x, y, phi
		}
		else if (cls == "CPosePDFSOG")
		{
			version(h, 2, "odometry action pose estimate (CPosePDFSOG)");
			// A mode: log-weight, a CPose2D member (a header of at least 2 bytes, 3 doubles, the
			// end flag), the covariance's upper triangle.
			const auto n = count("odometry action pose estimate mode count", 8 + 2 + 24 + 1 + 48, kMaxCount);
			for (std::uint32_t i = 0; i < n; ++i)
			{
				skip(8);
				pose2D("odometry action pose estimate mode mean");
				skip(6 * 8);
			}
		}
		else if (cls == "CPosePDFGrid")
		{
			version(h, 0, "odometry action pose estimate (CPosePDFGrid)");
			skip(8 * 8 + 4 * 4 + 3 * 4);  // limits and resolutions, sizes, left indices
			skip(times(8, count("odometry action pose estimate grid cell count", 8, kMaxGridCells)));
		}
		else  // MRPT reads any object there and then uses it as a pose PDF (a null pointer for a CPose2D)
			refuse(h.start, "odometry action pose estimate of class '" + printable(h.name) +
								"': not a 2D pose PDF (CPosePDFGaussian, CPosePDFGaussianInf, CPosePDFParticles, "
								"CPosePDFSOG or CPosePDFGrid)");
		end();
	}

	void move2D(const Header& h)
	{
		version(h, 7, "odometry action (CActionRobotMovement2D)");
		if (u32() == kOdometryEstimate)	 // the raw increment and the motion model that MRPT applies on reading
		{
			pose2D("odometry action increment");
			const auto modelAt = m_c.position();
			const auto model = u32();
			if (model != kGaussianModel && model != kThrunModel)  // MRPT samples Thrun's model for any other value
				refuse(
					modelAt, "odometry action motion model " + std::to_string(model) + ", neither Gaussian (" +
								 std::to_string(kGaussianModel) + ") nor Thrun (" + std::to_string(kThrunModel) + ")");
			skip(6 * 4);  // Gaussian model
			const auto at = m_c.position();
			const auto particles = u32();
			if (model == kThrunModel && particles > kMaxThrunParticles)
				refuse(
					at, "odometry action Thrun motion model particle count " + std::to_string(particles) +
							" is more than " + std::to_string(kMaxThrunParticles));
			skip(6 * 4);  // Thrun model
		}
		else
			posePdf2D();
		if (u8()) skip(3 * 8);	// velocities
		if (u8()) skip(2 * 4);	// encoder ticks
		skip(8);  // timestamp
	}

	void move3D(const Header& h)
	{
		version(h, 1, "3D odometry action (CActionRobotMovement3D)");
		skip(4);  // estimation method
		const Header pdf = header();  // CPose3DPDFGaussian, a member
		version(pdf, 1, "3D odometry action pose estimate");
		pose3D("3D odometry action pose estimate mean");
		skip(21 * 8);  // covariance, upper triangle
		end();
		skip(count("3D odometry action velocity flag count", 1, kMaxCount));
		skip(times(4, count("3D odometry action velocity count", 4, kMaxCount)));
		skip(8);  // timestamp
	}

	void collection(const Header& h)
	{
		const bool frame = is(h, kSensoryFrame);
		version(h, frame ? 2 : 0, frame ? "sensory frame" : "action collection");
		const auto n = count(frame ? "sensory frame observation count" : "action collection action count", 2, kMaxCount);
		for (std::uint32_t i = 0; i < n; ++i) object(frame ? "observation" : "action");
	}

	CCheckCursor& m_c;
};
}  // namespace

void checkRawlogLayout(CCheckCursor& cursor)
{
	Walker walker(cursor);
	// True while the walk is at an entry of the file (false after it resumed at a header it
	// found, which may be nested), until it has walked a sensory frame or action collection.
	bool atEntry = true;
	while (!cursor.atEnd())
	{
		const auto start = cursor.position();
		try
		{
			atEntry = walker.object(atEntry ? "entry" : "") || atEntry;
		}
		catch (const Lost&)
		{
			// MRPT reads an object of another class unchecked, or refuses it (a corrupt header or
			// end flag): the walk goes on at the next object of a class it knows.
			if (cursor.position() == start) cursor.skip(1);
			atEntry = false;
			if (cursor.find(kWalked) < 0) return;
		}
		catch (const DataEnded&)
		{
			return;
		}
		catch (const Refused&)
		{
			return;	 // reading stops there
		}
	}
}
}  // namespace spf
