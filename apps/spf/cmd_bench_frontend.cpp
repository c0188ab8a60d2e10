// `spf bench frontend`: time per frame of each step of the semantic front-end, on synthetic
// vineyard scans / RGB-D frames and, with --dataset, on the real scans of a dataset folder.

#include <opencv2/imgproc.hpp>

#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>

#include "BenchGroup.h"
#include "CommandRegistry.h"
#include "libspf/core/Error.h"
#include "libspf/frontend/CameraLandmarkProjector.h"
#include "libspf/frontend/LidarLandmarkDetector.h"
#include "libspf/frontend/MapLandmarkClassifier.h"
#include "libspf/frontend/SemanticScanBuilder.h"
#include "libspf/frontend/SyntheticScan.h"
#include "libspf/frontend/YoloSegDecoder.h"
#include "libspf/io/DatasetReader.h"
#include "libspf/io/LidarCsv.h"

namespace
{
using namespace spf;
using namespace spf::frontend;
using Clock = std::chrono::steady_clock;

struct BenchFrontendOptions
{
	std::string dataset;
	int frames = 200;
	int repeats = 3;
	std::uint64_t seed = 1;
};

// CPU time of this thread [us]: on a shared machine wall time also counts other processes.
double threadCpuMicros()
{
	timespec ts{};
	clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
	return ts.tv_sec * 1e6 + ts.tv_nsec * 1e-3;
}

// Runs `step(i)` for i in [0, n) `repeats` times; reports the best run's mean CPU and wall time
// per frame, and its slowest frame (CPU).
void timeCase(const char* name, int n, int repeats, const std::function<void(int)>& step)
{
	double bestCpu = 1e300, bestWall = 0, worstOfBest = 0;
	for (int r = 0; r < repeats; ++r)
	{
		double cpu = 0, worst = 0;
		const auto w0 = Clock::now();
		for (int i = 0; i < n; ++i)
		{
			const double t0 = threadCpuMicros();
			step(i);
			const double us = threadCpuMicros() - t0;
			cpu += us;
			worst = std::max(worst, us);
		}
		const double wall = std::chrono::duration<double, std::micro>(Clock::now() - w0).count();
		if (cpu / n < bestCpu) bestCpu = cpu / n, bestWall = wall / n, worstOfBest = worst;
	}
	std::printf("  %-50s %5d frames %10.1f us CPU/frame  (wall %.1f, max CPU %.1f)\n", name, n, bestCpu, bestWall,
		worstOfBest);
}

// Depth image (depth camera, MRPT convention) of vertical cylinders, and their masks.
void renderCylinders(const mrpt::img::TCamera& K, const std::vector<SyntheticCircle>& cyl, CameraFrame& f,
	InstanceMaskSet& masks)
{
	f.depthCamera = K;
	f.colourCamera = K;
	f.depth = cv::Mat1f(int(K.nrows), int(K.ncols), 0.f);
	masks.space = MaskImageSpace::Depth;
	masks.masks.clear();
	for (std::size_t k = 0; k < cyl.size(); ++k)
		masks.masks.push_back({cv::Mat1b(f.depth.size(), uchar(0)), cyl[k].cls, 1.f, int(k), cv::Rect()});
	for (int r = 0; r < f.depth.rows; ++r)
		for (int c = 0; c < f.depth.cols; ++c)
		{
			const double dy = (K.cx() - c) / K.fx(), dz = (K.cy() - r) / K.fy();
			double best = 8.0;	// a background wall at 8 m
			int hit = -1;
			for (std::size_t k = 0; k < cyl.size(); ++k)
			{
				const auto& q = cyl[k];
				const double a = 1 + dy * dy, b = -2 * (q.x + dy * q.y), cc = q.x * q.x + q.y * q.y - q.r * q.r;
				const double disc = b * b - 4 * a * cc;
				if (disc < 0) continue;
				const double t = (-b - std::sqrt(disc)) / (2 * a);
				if (t > 0 && t < best && std::abs(t * dz) < 0.8) best = t, hit = int(k);
			}
			f.depth(r, c) = float(best);
			if (hit >= 0) masks.masks[std::size_t(hit)].mask(r, c) = 255;
		}
	for (auto& m : masks.masks) m.bounds = cv::boundingRect(m.mask);  // as the mask sources provide
}

/** LiDAR path on synthetic vineyard scans (1083 beams over 360 deg): detection, map-matching
 * classification, beam labelling with and without the background cap, and all of it. */
void benchSyntheticLidar(const BenchFrontendOptions& o, const LidarLandmarkDetector& detector, const SemanticScanBuilder& builder)
{
	TSemanticScanBuilderOptions noCapOpts;
	noCapOpts.maxBackgroundBeams = 0;
	const SemanticScanBuilder builderNoCap(noCapOpts);
	std::vector<PlanarScan> synth;
	for (int i = 0; i < o.frames; ++i) synth.push_back(renderSyntheticScan(vineyardScene(o.seed + std::uint64_t(i))));
	std::vector<std::vector<BevLandmark>> dets(synth.size());
	std::printf("synthetic vineyard scans (1083 beams, two rows of trunks/posts, clutter):\n");
	timeCase("LiDAR landmark detection", o.frames, o.repeats, [&](int i) { dets[std::size_t(i)] = detector.detect(synth[std::size_t(i)]); });
	// A map around the robot for the classifier: the scene's own circles.
	std::vector<Landmark> mapLms;
	for (const auto& c : vineyardScene(o.seed).circles) mapLms.push_back({c.x, c.y, c.cls, 0, ""});
	const MapLandmarkClassifier classifier(mapLms);
	timeCase("map-matching classification", o.frames, o.repeats, [&](int i) {
		auto d = dets[std::size_t(i)];
		classifier.classify(d, mrpt::poses::CPose2D());
	});
	for (auto& d : dets)
		for (auto& l : d)
			if (!l.cls) l.cls = LandmarkClass::Trunk;
	timeCase("beam labelling (<= 120 background beams)", o.frames, o.repeats,
		[&](int i) { builder.build(synth[std::size_t(i)], dets[std::size_t(i)]); });
	timeCase("beam labelling (no background cap)", o.frames, o.repeats,
		[&](int i) { builderNoCap.build(synth[std::size_t(i)], dets[std::size_t(i)]); });
	timeCase("whole LiDAR-only front-end -> CObservationSemanticScan", o.frames, o.repeats, [&](int i) {
		auto d = detector.detect(synth[std::size_t(i)]);
		classifier.classify(d, mrpt::poses::CPose2D());
		CObservationSemanticScan obs;
		builder.build(synth[std::size_t(i)], d).fillObservation(obs);
	});
}

/** Detection and beam labelling on the first --frames real scans of --dataset. */
void benchRealLidar(const BenchFrontendOptions& o, const LidarLandmarkDetector& detector, const SemanticScanBuilder& builder)
{
	const DatasetReader ds(o.dataset, true);
	std::vector<PlanarScan> real;
	for (const auto& f : ds.frames())
	{
		if (int(real.size()) >= o.frames) break;
		real.push_back(toPlanarScan(readLidarCsv(f.lidarPath)));
	}
	std::printf("real scans of %s (%zu beams):\n", o.dataset.c_str(), real.empty() ? 0 : real[0].size());
	std::vector<std::vector<BevLandmark>> rd(real.size());
	timeCase("LiDAR landmark detection", int(real.size()), o.repeats,
		[&](int i) { rd[std::size_t(i)] = detector.detect(real[std::size_t(i)]); });
	for (auto& d : rd)
		for (auto& l : d) l.cls = LandmarkClass::Trunk;
	timeCase("beam labelling (<= 120 background beams)", int(real.size()), o.repeats,
		[&](int i) { builder.build(real[std::size_t(i)], rd[std::size_t(i)]); });
}

/** The same masks seen by a coincident 1280x720 colour camera: registration + colour intrinsics. */
void toColourCamera(const CameraFrame& frame, const InstanceMaskSet& masks, CameraFrame& colourFrame, InstanceMaskSet& colourMasks)
{
	colourFrame = frame;
	colourFrame.colourCamera.ncols = 1280;
	colourFrame.colourCamera.nrows = 720;
	colourFrame.colourCamera.setIntrinsicParamsFromValues(633.9, 633.9, 639.6, 361.9);
	colourMasks.space = MaskImageSpace::Colour;
	for (const auto& m : masks.masks)
	{
		InstanceMask c = m;
		cv::resize(m.mask, c.mask, cv::Size(1280, 720), 0, 0, cv::INTER_NEAREST);
		c.bounds = cv::boundingRect(c.mask);
		colourMasks.masks.push_back(c);
	}
}

/** Camera path on an 848x480 RGB-D frame of 8 trunks: masks to BEV landmarks (minimum and
 * 10th-percentile depth, depth-image and colour-image masks). */
void benchCamera(const BenchFrontendOptions& o, int camFrames, std::mt19937_64& rng)
{
	std::uniform_real_distribution<double> u(-1, 1);
	std::vector<SyntheticCircle> cyl;
	for (int k = 0; k < 8; ++k) cyl.push_back({1.5 + k * 0.7, (k % 2 ? 1.25 : -1.25) + 0.1 * u(rng), 0.05, LandmarkClass::Trunk});
	mrpt::img::TCamera K;
	K.ncols = 848;
	K.nrows = 480;
	K.setIntrinsicParamsFromValues(419.92, 419.92, 426.27, 241.27);
	CameraFrame frame;
	InstanceMaskSet masks;
	renderCylinders(K, cyl, frame, masks);
	std::printf("RGB-D frame 848x480, %zu instance masks:\n", masks.masks.size());
	const CameraLandmarkProjector projector;
	timeCase("mask -> min depth -> BEV (depth-image masks)", camFrames, o.repeats, [&](int) { projector.project(frame, masks); });
	TCameraProjectorOptions p10;
	p10.depthPercentile = 10;
	const CameraLandmarkProjector projector10(p10);
	timeCase("mask -> 10th-percentile depth -> BEV", camFrames, o.repeats, [&](int) { projector10.project(frame, masks); });
	CameraFrame colourFrame;
	InstanceMaskSet colourMasks;
	toColourCamera(frame, masks, colourFrame, colourMasks);
	timeCase("colour masks 1280x720 (depth registration + BEV)", camFrames, o.repeats,
		[&](int) { projector.project(colourFrame, colourMasks); });
}

/** YOLO-seg output decoding (no network: a [1,38,8400] + [1,32,160,160] output). */
void benchYoloDecoding(const BenchFrontendOptions& o, int camFrames, std::mt19937_64& rng)
{
	std::uniform_real_distribution<double> u(-1, 1);
	const int nm = 32, nc = 2, C = 4 + nc + nm, N = 8400;
	int dsz[] = {1, C, N}, psz[] = {1, nm, 160, 160};
	cv::Mat det(3, dsz, CV_32F, cv::Scalar(0)), protos(4, psz, CV_32F);
	cv::randn(protos, 0, 2);
	for (int i = 0; i < 40; ++i)  // 40 candidates above threshold, 20 distinct objects
	{
		const int k = i * (N / 40);
		float* d = det.ptr<float>();
		d[0 * N + k] = float(60 + (i / 2) * 28);
		d[1 * N + k] = float(320 + 4 * (i % 2));
		d[2 * N + k] = 20;
		d[3 * N + k] = 160;
		d[(4 + (i / 2) % nc) * N + k] = 0.5f + 0.01f * float(i);  // pairs of duplicates
		for (int j = 0; j < nm; ++j) d[(4 + nc + j) * N + k] = float(u(rng));
	}
	const Letterbox lb = Letterbox::fit(1280, 720, 640, 640);
	std::printf("YOLO-seg output decoding (8400 candidates, 32 prototypes, 1280x720 masks):\n");
	timeCase("threshold + NMS + prototype masks", camFrames, o.repeats,
		[&](int) { decodeYoloSeg(det, protos, lb, YoloSegOptions{}); });
}

void runBench(const BenchFrontendOptions& o)
{
	cv::setNumThreads(1);  // one core, as the localiser's budget assumes
	std::printf("front-end timing per frame, best of %d runs, one thread\n", o.repeats);
	const LidarLandmarkDetector detector;
	const SemanticScanBuilder builder;
	benchSyntheticLidar(o, detector, builder);
	if (!o.dataset.empty()) benchRealLidar(o, detector, builder);
	// One engine for the camera scene and the YOLO output, drawn in that order.
	std::mt19937_64 rng(o.seed);
	const int camFrames = std::max(1, o.frames / 4);
	benchCamera(o, camFrames, rng);
	benchYoloDecoding(o, camFrames, rng);
}

void setupBenchFrontend(CLI::App& app)
{
	CLI::App* bench = spf::cli::benchGroup(app);
	auto o = std::make_shared<BenchFrontendOptions>();
	auto* fe = bench->add_subcommand("frontend", "Time per frame of the semantic front-end steps [us]");
	fe->add_option("--dataset", o->dataset, "Also time real scans of this dataset folder (data.csv + lidar/)");
	fe->add_option("--frames", o->frames, "Frames per case")->check(CLI::PositiveNumber)->capture_default_str();
	fe->add_option("--repeats", o->repeats, "Timing runs (the best is reported)")->check(CLI::PositiveNumber)->capture_default_str();
	fe->add_option("--seed", o->seed, "Seed of the synthetic scenes")->capture_default_str();
	fe->callback([o] { runBench(*o); });
}
SPF_REGISTER_COMMANDS(setupBenchFrontend)
}  // namespace
