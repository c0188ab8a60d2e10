// Instance-mask PNGs with their class tables (PngMaskSource, frontend.masks: png). The input
// is the frame's class table (<key>.csv) followed by the PNG: the bytes before the first PNG
// signature are the table (none: the directory's classes.csv, instance ids 1 to 8, serves),
// the rest is the PNG file.
#include <algorithm>
#include <filesystem>
#include <fstream>

#include "FuzzSupport.h"
#include "libspf/frontend/PngMaskSource.h"

SPF_FUZZ_TARGET(mask_png)
{
	namespace fs = std::filesystem;
	static const fs::path dir = [] {
		const fs::path d = fs::temp_directory_path() / ("spf-fuzz-masks-" + std::to_string(::getpid()));
		fs::create_directories(d);
		std::ofstream(d / "classes.csv") << "id,class,score\n1,trunk\n2,pole,0.5\n3,trunk\n4,post\n5,trunk\n6,pole\n7,trunk\n8,pole\n";
		return d;
	}();
	static const std::uint8_t signature[4] = {0x89, 'P', 'N', 'G'};
	const std::uint8_t* end = data + size;
	const std::uint8_t* png = std::search(data, end, signature, signature + 4);
	if (png == end) png = data;	 // no signature: all of it is the "PNG"
	std::ofstream(dir / "00000.png", std::ios::binary | std::ios::trunc)
		.write(reinterpret_cast<const char*>(png), std::streamsize(end - png));
	const fs::path table = dir / "00000.csv";
	if (png > data)
		std::ofstream(table, std::ios::binary | std::ios::trunc)
			.write(reinterpret_cast<const char*>(data), std::streamsize(png - data));
	else
		fs::remove(table);
	return spf::fuzz::expectOnlySpfErrors([&] {
		spf::frontend::PngMaskSource source(dir.string());
		spf::frontend::MaskRequest request;
		request.frameIndex = 0;
		source.masksFor(request);
	});
}
