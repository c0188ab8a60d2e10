#include "libspf/geo/VectorWriter.h"

#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <filesystem>
#include <memory>

#include "libspf/core/Error.h"
#include "libspf/geo/GdalErrors.h"

namespace spf
{
namespace
{
struct DatasetCloser
{
	void operator()(GDALDataset* ds) const { GDALClose(ds); }
};

OGRFieldType ogrType(VectorField::Type t)
{
	switch (t)
	{
		case VectorField::Type::Integer: return OFTInteger64;
		case VectorField::Type::Real: return OFTReal;
		case VectorField::Type::String: break;
	}
	return OFTString;
}

/** Points, lines, or (a mix) unknown. */
OGRwkbGeometryType layerGeometry(const std::vector<VectorFeatureOut>& features)
{
	std::size_t lines = 0;
	for (const auto& f : features) lines += f.line ? 1 : 0;
	return lines == 0 ? wkbPoint : lines == features.size() ? wkbLineString : wkbUnknown;
}

/** The layer with the spec's name, options and fields; srs may be null (no CRS). */
OGRLayer* createLayer(GDALDataset& ds, const std::string& path, const VectorLayerSpec& spec, OGRSpatialReference* srs,
	OGRwkbGeometryType geomType, GdalErrorCapture& gdal)
{
	std::vector<const char*> opts;
	for (const auto& o : spec.layerOptions) opts.push_back(o.c_str());
	opts.push_back(nullptr);
	OGRLayer* layer = ds.CreateLayer(spec.layerName.c_str(), srs, geomType, const_cast<char**>(opts.data()));
	if (!layer) throw Error(path + ": cannot create layer: " + gdal.failureText());
	for (const auto& f : spec.fields)
	{
		OGRFieldDefn def(f.name.c_str(), ogrType(f.type));
		if (layer->CreateField(&def) != OGRERR_NONE) throw Error(path + ": cannot create field '" + f.name + "': " + gdal.failureText());
	}
	gdal.throwIfFailed(path + ": cannot create layer");
	return layer;
}

void setValues(OGRFeature& feat, const VectorFeatureOut& in)
{
	for (std::size_t i = 0; i < in.values.size(); ++i)
	{
		const int idx = static_cast<int>(i);
		std::visit(
			[&](const auto& v) {
				using T = std::decay_t<decltype(v)>;
				if constexpr (std::is_same_v<T, std::monostate>)
					feat.SetFieldNull(idx);
				else if constexpr (std::is_same_v<T, std::string>)
					feat.SetField(idx, v.c_str());
				else if constexpr (std::is_same_v<T, long long>)
					feat.SetField(idx, static_cast<GIntBig>(v));
				else
					feat.SetField(idx, v);
			},
			in.values[i]);
	}
}

/** A line string, or a point (exactly one coordinate). */
void setGeometry(OGRFeature& feat, const VectorFeatureOut& in, const std::string& path, std::size_t n)
{
	if (in.line)
	{
		OGRLineString ls;
		for (const auto& [x, y] : in.xy) ls.addPoint(x, y);
		feat.SetGeometry(&ls);
		return;
	}
	if (in.xy.size() != 1) throw Error(path + ": feature " + std::to_string(n) + ": a point needs one coordinate");
	OGRPoint p(in.xy.front().first, in.xy.front().second);
	feat.SetGeometry(&p);
}
}  // namespace

void writeVectorFile(const std::string& path, const VectorLayerSpec& spec, const std::vector<VectorFeatureOut>& features)
{
	ensureGdalRegistered();
	GdalErrorCapture gdal;
	GDALDriver* drv = GetGDALDriverManager()->GetDriverByName(spec.driver.c_str());
	if (!drv) throw Error(path + ": no GDAL vector driver named '" + spec.driver + "'");

	std::error_code ec;
	if (std::filesystem::exists(path, ec)) drv->Delete(path.c_str());
	gdal.throwIfFailed(path + ": cannot replace the existing file");
	std::unique_ptr<GDALDataset, DatasetCloser> ds(drv->Create(path.c_str(), 0, 0, 0, GDT_Unknown, nullptr));
	if (!ds) throw Error(path + ": cannot create file: " + gdal.failureText());

	OGRSpatialReference srs;
	if (!spec.crs.empty())
	{
		if (srs.SetFromUserInput(spec.crs.c_str()) != OGRERR_NONE) throw Error(path + ": unknown CRS '" + spec.crs + "'");
		srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
	}
	OGRLayer* layer = createLayer(*ds, path, spec, spec.crs.empty() ? nullptr : &srs, layerGeometry(features), gdal);
	for (std::size_t n = 0; n < features.size(); ++n)
	{
		const auto& in = features[n];
		if (in.values.size() != spec.fields.size()) throw Error(path + ": feature " + std::to_string(n) + ": wrong number of values");
		OGRFeature feat(layer->GetLayerDefn());
		setValues(feat, in);
		setGeometry(feat, in, path, n);
		if (layer->CreateFeature(&feat) != OGRERR_NONE)
			throw Error(path + ": cannot write feature " + std::to_string(n) + ": " + gdal.failureText());
	}
	gdal.throwIfFailed(path + ": error while writing");
	ds.reset();	 // flushes; errors on close are errors of the write
	gdal.throwIfFailed(path + ": error while closing");
}

}  // namespace spf
