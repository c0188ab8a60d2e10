#include "libspf/io/BagConverter.h"

#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "libspf/core/PathChecks.h"
#include "libspf/core/Error.h"

namespace spf
{
namespace fs = std::filesystem;

bool isRosBag(const std::string& path)
{
	const fs::path p(path);
	if (isDirectory(p)) return pathExists(p / "metadata.yaml") && !pathExists(p / "data.csv");
	const std::string ext = p.extension().string();
	return ext == ".bag" || ext == ".db3" || ext == ".mcap";
}

BagConvertOptions defaultBagTool(const std::string& sourceDir)
{
	BagConvertOptions o;
	const char* py = std::getenv("SPF_PYTHON");
	const char* tool = std::getenv("SPF_BAG_TOOL");
	o.python = py && *py ? py : (fs::path(sourceDir) / ".venv" / "bin" / "python3").string();
	o.script = tool && *tool ? tool : (fs::path(sourceDir) / "tools" / "rosbag" / "spf_bag.py").string();
	return o;
}

namespace
{
// Runs argv[0] with the arguments, stdout and stderr into `log`; the exit status (or -1).
int runProcess(const std::vector<std::string>& argv, const std::string& log)
{
	std::vector<char*> args;
	for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
	args.push_back(nullptr);
	const pid_t pid = fork();
	if (pid < 0) return -1;
	if (pid == 0)
	{
		const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
		if (fd >= 0)
		{
			dup2(fd, STDOUT_FILENO);
			dup2(fd, STDERR_FILENO);
			close(fd);
		}
		execv(args[0], args.data());
		_exit(127);
	}
	int status = 0;
	if (waitpid(pid, &status, 0) < 0) return -1;
	return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string readText(const fs::path& p)
{
	std::ifstream in(p);
	return std::string(std::istreambuf_iterator<char>(in), {});
}

// The converter's "error: ..." lines (without the prefix), else its whole output.
std::string converterMessage(const std::string& log)
{
	std::istringstream in(log);
	std::string line, msg;
	while (std::getline(in, line))
		if (line.rfind("error: ", 0) == 0) msg += (msg.empty() ? "" : "; ") + line.substr(7);
	if (!msg.empty()) return msg;
	return log.size() > 2000 ? log.substr(log.size() - 2000) : log;
}

std::string str(const nlohmann::json& j, const char* key)
{
	return j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : std::string();
}
}  // namespace

BagConversion convertBag(const BagConvertOptions& o)
{
	if (!pathExists(o.bag)) throw Error(o.bag + ": no such bag file or folder");
	if (!pathExists(o.python))
		throw Error(o.bag + ": reading ROS bags needs the project's Python environment (" + o.python +
					", with rosbags): run `bash scripts/setup.sh`");
	if (!pathExists(o.script)) throw Error(o.script + ": the bag converter is missing");
	std::vector<std::string> argv = {o.python, o.script, "to-dataset", o.bag, o.outDir};
	auto topic = [&](const char* option, const std::string& value) {
		if (!value.empty()) argv.insert(argv.end(), {option, value});
	};
	const BagTopics& t = o.topics;
	topic("--lidar-topic", t.lidar), topic("--odom-topic", t.odom), topic("--rtk-topic", t.rtk);
	topic("--gps-topic", t.gps), topic("--depth-topic", t.depth), topic("--color-topic", t.color);
	topic("--mask-topic", t.mask), topic("--depth-info-topic", t.depthInfo), topic("--color-info-topic", t.colorInfo);
	topic("--base-frame", o.baseFrame);
	argv.insert(argv.end(), {"--max-age", std::to_string(o.maxAge)});

	fs::create_directories(o.outDir);
	const fs::path log = fs::path(o.outDir) / "convert.log";
	const int rc = runProcess(argv, log.string());
	if (rc != 0)
	{
		if (rc == 127) throw Error(o.bag + ": cannot run " + o.python);
		const std::string msg = converterMessage(readText(log));
		throw Error(msg.rfind(o.bag + ":", 0) == 0 ? msg : o.bag + ": " + msg);	 // named once
	}

	nlohmann::json j;
	try
	{
		j = nlohmann::json::parse(readText(fs::path(o.outDir) / "bag.json"));
	}
	catch (const nlohmann::json::exception& e)
	{
		throw Error(o.bag + ": the converter's bag.json is unreadable: " + e.what());
	}
	BagConversion c;
	const auto& tp = j["topics"];
	c.topics = {str(tp, "lidar"), str(tp, "odometry"), str(tp, "rtk"),		 str(tp, "gps"),	 str(tp, "depth"),
				str(tp, "color"), str(tp, "mask"),	   str(tp, "depth_info"), str(tp, "color_info")};
	c.frames = j.value("frames", std::size_t(0));
	c.scans = j.value("scans", std::size_t(0));
	c.cameraFrames = j.value("camera_frames", std::size_t(0));
	for (const auto& [reason, n] : j["dropped"].items()) c.dropped.emplace_back(reason, n.get<std::size_t>());
	c.groundTruth = j.value("ground_truth", false);
	c.recordedGps = j.value("recorded_gps", false);
	c.baseFrame = str(j, "base_frame");
	c.lidarFrame = str(j, "lidar_frame");
	if (j.contains("lidar_pose") && j["lidar_pose"].is_array()) c.lidarPose = j["lidar_pose"].get<std::vector<double>>();
	if (j.contains("camera_yaml") && j["camera_yaml"].is_string())
		c.cameraYaml = (fs::path(o.outDir) / j["camera_yaml"].get<std::string>()).string();
	return c;
}

std::string BagConversion::describe() const
{
	std::ostringstream o;
	auto name = [](const std::string& s) { return s.empty() ? std::string("-") : s; };
	o << "bag topics: lidar " << name(topics.lidar) << ", odometry " << name(topics.odom) << ", rtk "
	  << name(topics.rtk) << ", gps " << name(topics.gps) << ", depth " << name(topics.depth) << ", colour "
	  << name(topics.color) << ", mask " << name(topics.mask) << "\n";
	o << "bag frames: " << frames << " of " << scans << " scans (one frame per scan; camera at " << cameraFrames << ")";
	for (const auto& [reason, n] : dropped)
		if (n) o << "; dropped " << n << " (" << reason << ")";
	o << "\n";
	o << "bag mounts: base frame " << baseFrame << ", LiDAR frame " << lidarFrame << " "
	  << (lidarPose ? "from TF" : "not in TF (identity unless --lidar-pose)");
	if (cameraYaml) o << ", camera from CameraInfo + TF";
	o << "\n";
	if (!groundTruth)
		o << "bag GPS: no RTK fix topic: no ground truth; the filter gets the recorded fixes of " << topics.gps << "\n";
	else if (recordedGps)
		o << "bag GPS: ground truth from " << topics.rtk << ", the filter gets the recorded fixes of " << topics.gps
		  << " (their covariance as stated sigma)\n";
	else
		o << "bag GPS: the only fix topic " << topics.rtk
		  << " is RTK: it is the ground truth, the filter's GPS is degraded from it (--gps-noise)\n";
	return o.str();
}
}  // namespace spf
