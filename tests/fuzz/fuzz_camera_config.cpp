// Camera YAML files (spf import --camera, cfg/camera/*.yaml).
#include "FuzzSupport.h"
#include "libspf/io/CameraConfig.h"

SPF_FUZZ_TARGET(camera_config)
{
	const auto path = spf::fuzz::asFile(data, size, ".camera.yaml");
	return spf::fuzz::expectOnlySpfErrors([&] { spf::loadCameraConfig(path); });
}
