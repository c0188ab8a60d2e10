#include "libspf/io/DatasetImporter.h"

#include <mrpt/core/Clock.h>
#include <mrpt/math/wrap2pi.h>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <fstream>
#include <map>
#include <ostream>
#include <set>
#include <sstream>

#include "libspf/core/PathChecks.h"
#include "libspf/core/Error.h"
#include "libspf/io/InstanceMaskFile.h"
#include "libspf/io/RawlogWriter.h"
#include "libspf/io/TumTrajectory.h"
#include "libspf/io/DatasetObservations.h"
#include "libspf/obs/GpsFix.h"

namespace spf
{
namespace fs = std::filesystem;

namespace
{
// A frame-level problem raised while reading a frame's files.
struct FrameError
{
	SkipReason reason;
	std::string message;
};

double frameTime(const DatasetFrame& f, double rate)
{
	return f.timestamp ? *f.timestamp : kSyntheticEpoch + double(f.index) / rate;
}

cv::Mat readImage(const std::string& path, int flags, const char* what)
{
	cv::Mat img;
	try
	{
		img = cv::imread(path, flags);
	}
	catch (const cv::Exception& e)
	{
		throw FrameError{SkipReason::BadImage, path + ": cannot decode " + what + " image: " + e.what()};
	}
	if (img.empty()) throw FrameError{SkipReason::BadImage, path + ": cannot decode " + what + " image"};
	return img;
}

// Everything of one frame, built before anything is written (a bad frame writes nothing).
struct BuiltFrame
{
	mrpt::obs::CObservation2DRangeScan::Ptr scan;
	mrpt::obs::CObservationOdometry::Ptr odometry;
	mrpt::obs::CObservation3DRangeScan::Ptr camera;
	bool hasColor = false, hasMask = false;
	std::size_t nonFiniteBeams = 0, invalidBeams = 0;
};

BuiltFrame buildFrame(
	const DatasetFrame& f, mrpt::Clock::time_point t, const ImportOptions& opts, double odomYawOffset, bool& missingImages)
{
	BuiltFrame b;
	if (!pathExists(f.lidarPath))
		throw FrameError{SkipReason::MissingLidar, f.lidarPath + ": missing LiDAR file (data.csv line " +
													   std::to_string(f.line) + ")"};
	try
	{
		const auto csv = readLidarCsv(f.lidarPath);
		b.scan = makeScanObservation(csv, opts.lidarPose, t, opts.lidarStdError);
		b.nonFiniteBeams = csv.nonFiniteRanges;
		for (std::size_t i = 0; i < b.scan->getScanSize(); ++i) b.invalidBeams += !b.scan->getScanRangeValidity(i);
	}
	catch (const Error& e)
	{
		throw FrameError{SkipReason::BadLidar, e.what()};
	}
	b.odometry = makeOdometryObservation(f.odomX, f.odomY, f.odomYaw() + odomYawOffset, t);

	missingImages = f.depthPath.empty() || !pathExists(f.depthPath);
	if (!missingImages)
	{
		const cv::Mat depth = readImage(f.depthPath, cv::IMREAD_ANYDEPTH, "depth");
		if (depth.type() != CV_16UC1)
			throw FrameError{SkipReason::BadImage, f.depthPath + ": depth image must be 16-bit single-channel"};
		cv::Mat color;
		if (!f.rgbPath.empty() && pathExists(f.rgbPath)) color = readImage(f.rgbPath, cv::IMREAD_COLOR, "colour");
		std::optional<InstanceMask> mask;
		if (pathExists(f.maskPath))
		{
			try
			{
				mask = readInstanceMaskFile(f.maskPath);
			}
			catch (const Error& e)
			{
				throw FrameError{SkipReason::BadMask, e.what()};
			}
		}
		if (mask && mask->ids.size() != depth.size())
			throw FrameError{SkipReason::BadMask, f.maskPath + ": mask size differs from the depth image"};
		try
		{
			b.camera = makeRgbdObservation(depth, color, mask ? &*mask : nullptr, opts.camera, t);
		}
		catch (const Error& e)
		{
			throw FrameError{mask && std::string(e.what()).find("mask") != std::string::npos ? SkipReason::BadMask
																								: SkipReason::BadImage,
							 f.depthPath + ": " + e.what()};
		}
		b.hasColor = !color.empty();
		b.hasMask = mask.has_value();
	}
	return b;
}

std::vector<const DatasetFrame*> selectFrames(const DatasetReader& reader, const ImportOptions& opts)
{
	std::vector<const DatasetFrame*> inRange;
	for (const auto& f : reader.frames())
		if ((!opts.firstIndex || f.index >= *opts.firstIndex) && (!opts.endIndex || f.index < *opts.endIndex))
			inRange.push_back(&f);
	std::vector<const DatasetFrame*> out;
	for (std::size_t i = 0; i < inRange.size(); i += opts.every) out.push_back(inRange[i]);
	return out;
}

std::string formatOrigin(const GeoOrigin& o)
{
	char buf[128];
	std::snprintf(buf, sizeof(buf), "lat %.10f lon %.10f h %.3f", o.latDeg(), o.lonDeg(), o.heightM());
	return buf;
}

std::string fmt1(double v)
{
	char buf[32];
	std::snprintf(buf, sizeof(buf), "%.1f", v);
	return buf;
}

void throwOrRecord(const FrameProblem& p, const ImportOptions& opts, ImportSummary& s)
{
	if (!opts.skipBad) throw Error(p.message);
	s.skipped.push_back(p);
}
}  // namespace

OdomYawEvidence odomYawCheck(const std::vector<DatasetFrame>& frames, const OdomYawCheckOptions& opts)
{
	std::vector<double> angles;	 // motion direction - heading [deg], in (-180, 180]
	const DatasetFrame* anchor = nullptr;
	for (const auto& f : frames)
	{
		if (!anchor)
		{
			anchor = &f;
			continue;
		}
		const double dx = f.odomX - anchor->odomX, dy = f.odomY - anchor->odomY;
		if (std::hypot(dx, dy) < opts.minStep) continue;
		angles.push_back(mrpt::math::wrapToPi(std::atan2(dy, dx) - anchor->odomYaw()) * 180.0 / M_PI);
		anchor = &f;
	}
	OdomYawEvidence e;
	e.steps = angles.size();
	if (angles.empty()) return e;
	auto median = [](std::vector<double> v) {
		std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
		return v[v.size() / 2];
	};
	auto wrapDeg = [](double d) { return mrpt::math::wrapToPi(d * M_PI / 180.0) * 180.0 / M_PI; };
	e.spread = 1e9;
	for (const double k : {0.0, 90.0, 180.0, -90.0})
	{
		std::vector<double> dev;
		for (const double a : angles) dev.push_back(std::abs(wrapDeg(a - k)));
		const double sp = median(dev);
		if (sp < e.spread) e.spread = sp, e.nearest90 = k;
	}
	std::vector<double> rel;
	for (const double a : angles) rel.push_back(wrapDeg(a - e.nearest90));
	e.median = e.nearest90 + median(rel);
	e.clear = e.steps >= opts.minSteps && e.spread <= opts.maxSpread;
	return e;
}

namespace
{
void checkImportOptions(const ImportOptions& opts)
{
	if (!(opts.rate > 0) || !std::isfinite(opts.rate)) throw Error("--rate must be > 0 Hz");
	if (opts.every < 1) throw Error("--every must be >= 1");
	if (opts.firstIndex && opts.endIndex && *opts.endIndex <= *opts.firstIndex)
		throw Error("--frames A:B needs A < B");
	if ((!opts.gtTumPath.empty() || !opts.noisyGpsTumPath.empty()) && !opts.origin)
		throw Error("--gt and --noisy-gps-tum need the map's local frame: give --map MAP or --origin lat,lon[,h]");
}

// The odometry heading offset [rad]: given, or measured on the whole valid track (then an
// error unless the evidence is clear); its source and value go into the summary.
double resolveOdomYawOffset(const DatasetReader& reader, const ImportOptions& opts, ImportSummary& s)
{
	double odomYawOffset = opts.odomYawOffset;
	if (opts.odomYawAuto)
	{
		const OdomYawCheckOptions check;
		const auto e = odomYawCheck(reader.frames(), check);
		const std::string evidence = "median (motion direction - odometry heading) " + fmt1(e.median) + " deg over " +
									 std::to_string(e.steps) + " steps of " + fmt1(check.minStep) + " m, spread " +
									 fmt1(e.spread) + " deg";
		if (!e.clear)
			throw Error(reader.csvPath() + ": --odom-yaw-offset auto: the odometry's heading offset is not clear (" +
						(e.steps ? evidence : "no step of " + fmt1(check.minStep) + " m") + "; needs " +
						std::to_string(check.minSteps) + " steps within " + fmt1(check.maxSpread) +
						" deg of a multiple of 90): give --odom-yaw-offset DEG (0: the odometry's x axis points forwards)");
		odomYawOffset = e.nearest90 * M_PI / 180.0;
		s.odomYawSource = "auto: " + evidence;
	}
	else
		s.odomYawSource = "--odom-yaw-offset";
	s.odomYawOffsetDeg = odomYawOffset * 180.0 / M_PI;
	if (std::abs(s.odomYawOffsetDeg) < 1e-9) s.odomYawOffsetDeg = 0;
	return odomYawOffset;
}

struct DegradedFix
{
	GpsFix fix;
	GpsNoiseSample noise;  //!< the fix's offset from the RTK position, and its stated sigma
	mrpt::math::TPoint3D trueEnu;  //!< the RTK position in the local frame
};

// The fix the filter gets: a recorded one as it is (its offset from the RTK is the "noise"),
// else the RTK position plus the noise model's sample, back to WGS84.
DegradedFix degradedFix(const DatasetFrame& f, double tSec, mrpt::Clock::time_point t, const GeoOrigin& origin,
	const ImportOptions& opts, GpsNoiseModel& noise, const std::string& csvPath)
{
	DegradedFix d;
	GpsFix& fix = d.fix;
	GpsNoiseSample& n = d.noise;
	fix.timestamp = t;
	const double hTrue = f.hasAltitude ? f.rtk.height_m : origin.heightM();
	d.trueEnu = origin.toLocal({f.rtk.lat_deg, f.rtk.lon_deg, hTrue});
	const auto& trueEnu = d.trueEnu;
	if (f.recordedGps)
	{
		const auto enu = origin.toLocal(*f.recordedGps);
		n.east = enu.x - trueEnu.x, n.north = enu.y - trueEnu.y;
		n.statedSigma = f.recordedGpsSigma >= 0 ? f.recordedGpsSigma : opts.gpsNoise.statedSigma;
		if (n.statedSigma < 0)
			throw Error(csvPath + ":" + std::to_string(f.line) +
						": gps_sigma not stated (covariance unknown): give --gps-stated-sigma");
		fix.position = *f.recordedGps;
		fix.fixQuality = 1;
	}
	else
	{
		n = noise.sample(tSec);
		fix.position = origin.toGeodetic({trueEnu.x + n.east, trueEnu.y + n.north, trueEnu.z});
		fix.fixQuality = opts.gpsNoise.kind == GpsNoiseParams::Kind::None ? 4 : 1;
	}
	fix.sigma_m = n.statedSigma;
	return d;
}

std::string imageNote(bool imageColumns, std::size_t framesWithoutImages, std::size_t written,
	const std::string& firstMissingImage)
{
	if (imageColumns && framesWithoutImages > 0)
		return framesWithoutImages == written
			? "no images: the depth images of all " + std::to_string(written) + " frames are absent (e.g. " +
				firstMissingImage + "): no CAMERA observations"
			: std::to_string(framesWithoutImages) + " of " + std::to_string(written) +
				" frames have no depth image (first: " + firstMissingImage + ")";
	if (!imageColumns) return "no image columns in data.csv: no CAMERA observations";
	return {};
}

template <typename T>
T medianOf(std::vector<T>& v)
{
	std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
	return v[v.size() / 2];
}

// The dataset's rows, valid frames and timestamp source, and the local frame's origin (given,
// or the first fix), into the summary.
void describeDataset(const DatasetReader& reader, const ImportOptions& opts, ImportSummary& s)
{
	s.rows = reader.rowCount();
	s.skipped = reader.problems();
	s.validFrames = reader.frames().size();
	if (reader.frames().empty()) throw Error(reader.csvPath() + ": no valid frame (all rows bad)");
	s.timestampSource = reader.hasTimestampColumn()
							? std::string("data.csv column 'timestamp'")
							: "synthesised: t = " + std::to_string(int(kSyntheticEpoch)) + " s + index / " +
								  std::to_string(opts.rate) + " Hz (the layout has no timestamps)";
	if (opts.origin)
	{
		s.origin = *opts.origin;
		s.originSource = opts.originSource;
	}
	else
	{
		const auto& p = reader.frames().front().rtk;
		s.origin = GeoOrigin(p.lat_deg, p.lon_deg, p.height_m);
		s.originSource = "first fix (no --map/--origin; only used to apply the GPS noise)";
	}
}

// The whole valid RTK track in the local frame, with headings from the direction of motion
// (denser than the selection: better smoothing); the ground truth of every written frame.
struct RtkTrack
{
	std::vector<double> t, x, y;
	std::map<const DatasetFrame*, std::size_t> index;
	TrackHeading heading;

	TumPose poseAt(const DatasetFrame& f, double tSec) const
	{
		const std::size_t i = index.at(&f);
		return TumPose::planar(tSec, x[i], y[i], heading.yaw[i]);
	}
};

RtkTrack rtkTrack(const DatasetReader& reader, const GeoOrigin& origin, const ImportOptions& opts)
{
	RtkTrack track;
	for (const auto& f : reader.frames())
	{
		GeodeticPoint g = f.rtk;
		if (!f.hasAltitude) g.height_m = origin.heightM();
		const auto p = origin.toLocal(g);
		track.index[&f] = track.t.size();
		track.t.push_back(frameTime(f, opts.rate));
		track.x.push_back(p.x);
		track.y.push_back(p.y);
	}
	track.heading = computeTrackHeading(track.t, track.x, track.y, opts.heading);
	return track;
}

// The frames the import writes, by --frames / --every; none is an error.
std::vector<const DatasetFrame*> selectFramesOrThrow(
	const DatasetReader& reader, const ImportOptions& opts, ImportSummary& s)
{
	s.recordedGps = reader.hasRecordedGps();
	if (s.recordedGps && opts.gpsNoise.kind != GpsNoiseParams::Kind::None)
		throw Error(reader.csvPath() + ": the dataset carries recorded GPS fixes (gps_* columns), which the filter "
									   "gets as recorded: --gps-noise degrades RTK-only recordings and does not apply");
	auto selected = selectFrames(reader, opts);
	s.selected = selected.size();
	if (selected.empty()) throw Error(reader.csvPath() + ": --frames/--every select no frame");
	return selected;
}

// Writes one frame's observations (scan, odometry, GPS fix, camera) and counts them.
void writeFrame(RawlogWriter& out, const BuiltFrame& b, const GpsFix& fix, ImportSummary& s)
{
	out.write(*b.scan);
	out.write(*b.odometry);
	out.write(*makeGpsObservation(fix));
	s.observations += 3;
	++s.scans, ++s.odometry, ++s.gpsFixes;
	s.beams += b.scan->getScanSize();
	s.invalidBeams += b.invalidBeams;
	s.nonFiniteBeams += b.nonFiniteBeams;
	if (b.camera)
	{
		out.write(*b.camera);
		++s.observations, ++s.cameraFrames;
		s.colorImages += b.hasColor, s.masks += b.hasMask;
	}
	++s.written;
}

// What the written frames were: the GPS degradation applied, the odometry's motion direction
// against its heading, the frames without images; summarised at the end.
class ImportStatistics
{
public:
	void addFix(const GpsNoiseSample& n)
	{
		statedSigmas_.push_back(n.statedSigma);
		sumE2_ += n.east * n.east;
		sumN2_ += n.north * n.north;
		radii_.push_back(std::hypot(n.east, n.north));
		outliers_ += n.outlier;
	}
	void addOdometry(const mrpt::poses::CPose2D& od)
	{
		if (lastOdom_ && std::hypot(od.x() - lastOdom_->x(), od.y() - lastOdom_->y()) > 0.2)
		{
			const double motion = std::atan2(od.y() - lastOdom_->y(), od.x() - lastOdom_->x());
			odomAngles_.push_back(std::abs(mrpt::math::wrapToPi(motion - lastOdom_->phi())) * 180.0 / M_PI);
		}
		lastOdom_ = od;
	}
	void addMissingImages(const DatasetFrame& f)
	{
		if (framesWithoutImages_++ == 0)
			firstMissingImage_ = f.depthPath.empty() ? "frame " + std::to_string(f.index) + ", no depth_image" : f.depthPath;
	}
	void summarise(bool imageColumns, ImportSummary& s)
	{
		s.imageNote = imageNote(imageColumns, framesWithoutImages_, s.written, firstMissingImage_);
		const double n = double(radii_.size());
		s.noiseRmsEast = std::sqrt(sumE2_ / n);
		s.noiseRmsNorth = std::sqrt(sumN2_ / n);
		s.noiseMaxRadius = *std::max_element(radii_.begin(), radii_.end());
		s.noiseMedianRadius = medianOf(radii_);
		s.noiseOutliers = outliers_;
		if (s.recordedGps) s.statedSigma = medianOf(statedSigmas_);	 // the median stated
		s.odomMovingSteps = odomAngles_.size();
		if (!odomAngles_.empty()) s.odomMotionVsHeadingDeg = medianOf(odomAngles_);
	}

private:
	std::vector<double> radii_, statedSigmas_, odomAngles_;
	double sumE2_ = 0, sumN2_ = 0;
	std::size_t outliers_ = 0;
	std::optional<mrpt::poses::CPose2D> lastOdom_;
	std::size_t framesWithoutImages_ = 0;
	std::string firstMissingImage_;
};

// The ground-truth and degraded-GPS TUM files, when asked for.
void writeTrajectories(const ImportOptions& opts, const std::vector<TumPose>& gt, const std::vector<TumPose>& noisy,
	ImportSummary& s)
{
	const std::vector<std::string> frameNote = {
		"frame: local ENU of origin " + formatOrigin(s.origin) + " (" + s.originSource + ")",
		"timestamps: " + s.timestampSource};
	if (!opts.gtTumPath.empty())
	{
		auto comments = frameNote;
		comments.insert(comments.begin(), "spf import: RTK ground truth, heading from the direction of motion");
		writeTum(opts.gtTumPath, gt, comments);
		s.gtPoses = gt.size();
	}
	if (!opts.noisyGpsTumPath.empty())
	{
		auto comments = frameNote;
		comments.insert(
			comments.begin(), "spf import: degraded GPS fixes (" + s.noiseDescription + ", seed " +
								  std::to_string(opts.seed) + "); orientation not observed (identity)");
		writeTum(opts.noisyGpsTumPath, noisy, comments);
		s.noisyGpsPoses = noisy.size();
	}
}

void reportProgress(const ImportOptions& opts, std::size_t done, std::size_t total)
{
	const std::size_t step = std::max<std::size_t>(1, total / 10);
	if (opts.progress && (done % step == 0 || done == total))
		*opts.progress << "import: " << done << "/" << total << " frames\n" << std::flush;
}
}  // namespace

ImportSummary importDataset(const ImportOptions& opts)
{
	const auto start = std::chrono::steady_clock::now();
	checkImportOptions(opts);

	ImportSummary s;
	const DatasetReader reader(opts.datasetDir, !opts.skipBad);
	describeDataset(reader, opts, s);
	const RtkTrack track = rtkTrack(reader, s.origin, opts);
	s.gtReliableHeadings = track.heading.reliableCount;
	const double odomYawOffset = resolveOdomYawOffset(reader, opts, s);
	const auto selected = selectFramesOrThrow(reader, opts, s);

	GpsNoiseModel noise(opts.gpsNoise, opts.seed);
	s.noiseDescription = s.recordedGps ? "recorded fixes (gps_* columns), offsets from the RTK track"
									   : opts.gpsNoise.describe();
	s.statedSigma = opts.gpsNoise.effectiveStatedSigma();
	RawlogWriter out(opts.rawlogPath);
	std::vector<TumPose> gt, noisy;
	ImportStatistics stats;
	for (std::size_t k = 0; k < selected.size(); ++k)
	{
		const DatasetFrame& f = *selected[k];
		const double tSec = frameTime(f, opts.rate);
		const auto t = mrpt::Clock::fromDouble(tSec);
		BuiltFrame b;
		bool missingImages = false;
		try
		{
			b = buildFrame(f, t, opts, odomYawOffset, missingImages);
		}
		catch (const FrameError& e)
		{
			throwOrRecord({f.line, std::to_string(f.index), e.reason, e.message}, opts, s);
			continue;
		}
		if (missingImages && reader.hasImageColumns()) stats.addMissingImages(f);
		const DegradedFix d = degradedFix(f, tSec, t, s.origin, opts, noise, reader.csvPath());
		writeFrame(out, b, d.fix, s);
		stats.addFix(d.noise);
		stats.addOdometry(b.odometry->odometry);
		gt.push_back(track.poseAt(f, tSec));
		noisy.push_back(TumPose::planar(tSec, d.trueEnu.x + d.noise.east, d.trueEnu.y + d.noise.north, 0.0));
		reportProgress(opts, k + 1, selected.size());
	}
	if (s.written == 0) throw Error(reader.csvPath() + ": every selected frame was bad, nothing imported");
	out.close();

	writeTrajectories(opts, gt, noisy, s);
	stats.summarise(reader.hasImageColumns(), s);
	s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
	return s;
}

std::string formatSummary(const ImportSummary& s)
{
	std::ostringstream o;
	o.setf(std::ios::fixed);
	o.precision(3);
	o << "frames: " << s.written << " written of " << s.rows << " rows (" << s.selected << " selected)\n";
	o << "observations: " << s.observations << " (LIDAR scans " << s.scans << ", ODOMETRY " << s.odometry
	  << ", GPS fixes " << s.gpsFixes << ", CAMERA " << s.cameraFrames << " with colour " << s.colorImages
	  << ", masks " << s.masks << ")\n";
	o << "beams: " << s.beams << ", invalid " << s.invalidBeams << " (no return or out of range; " << s.nonFiniteBeams
	  << " written as nan/inf)\n";
	if (!s.imageNote.empty()) o << "images: " << s.imageNote << "\n";
	o << "timestamps: " << s.timestampSource << "\n";
	o << "origin: " << formatOrigin(s.origin) << " (" << s.originSource << ")\n";
	o << "gps noise: " << s.noiseDescription << (s.recordedGps ? ", median stated sigma " : ", stated sigma ")
	  << s.statedSigma << " m; applied: rms east "
	  << s.noiseRmsEast << " m, rms north " << s.noiseRmsNorth << " m, CEP " << s.noiseMedianRadius << " m, max "
	  << s.noiseMaxRadius << " m, outliers " << s.noiseOutliers << "\n";
	o << "odometry heading offset: " << std::setprecision(1) << s.odomYawOffsetDeg << " deg applied ("
	  << s.odomYawSource << ")\n"
	  << std::setprecision(3);
	if (s.odomMovingSteps)
	{
		o << "odometry: median |motion direction - heading| " << std::setprecision(1) << s.odomMotionVsHeadingDeg
		  << " deg over " << s.odomMovingSteps << " moving steps";
		if (s.odomMotionVsHeadingDeg > 90)
			o << " -- WARNING: the odometry moves backwards along its own x axis; if the robot drives "
				 "forwards (as the LiDAR/RTK heading says), re-import with --odom-yaw-offset auto (or 180)";
		o << "\n" << std::setprecision(3);
	}
	if (s.gtPoses)
		o << "ground truth: " << s.gtPoses << " poses; heading from motion at " << s.gtReliableHeadings << " of "
		  << s.validFrames << " valid frames, held at the others (standing)\n";
	if (s.noisyGpsPoses) o << "noisy gps: " << s.noisyGpsPoses << " poses\n";
	o << "skipped: " << s.skipped.size() << "\n";
	std::map<SkipReason, std::vector<const FrameProblem*>> byReason;
	for (const auto& p : s.skipped) byReason[p.reason].push_back(&p);
	for (const auto& [reason, list] : byReason)
	{
		o << "  " << toString(reason) << ": " << list.size() << " (data.csv lines";
		for (const auto* p : list) o << " " << p->line;
		o << ")\n";
		for (std::size_t i = 0; i < list.size() && i < 5; ++i) o << "    " << list[i]->message << "\n";
		if (list.size() > 5) o << "    ... " << list.size() - 5 << " more\n";
	}
	o << "time: " << s.seconds << " s\n";
	return o.str();
}
}  // namespace spf
