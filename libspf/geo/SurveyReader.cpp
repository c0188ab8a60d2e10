#include "libspf/geo/SurveyReader.h"

#include <cpl_vsi.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <memory>
#include <regex>
#include <sstream>
#include <strings.h>

#include "libspf/core/Error.h"
#include "libspf/geo/GdalErrors.h"

namespace spf
{
std::string SurveyFeature::label() const
{
	std::string s = "feature FID " + std::to_string(fid);
	if (!name.empty()) s += " (" + name + ")";
	return s;
}

std::optional<std::string> SurveyFeature::attribute(const std::string& key) const
{
	const auto it = attributes.find(key);
	if (it == attributes.end()) return std::nullopt;
	return it->second;
}

void Survey::fail(const SurveyFeature& f, const std::string& reason) const
{
	throw Error(path + ": " + f.label() + ": " + reason);
}

const std::string& Survey::requireAttribute(const SurveyFeature& f, const std::string& key) const
{
	const auto it = f.attributes.find(key);
	if (it == f.attributes.end() || it->second.empty()) fail(f, "missing attribute '" + key + "'");
	return it->second;
}

namespace
{
struct DatasetCloser
{
	void operator()(GDALDataset* ds) const { GDALClose(ds); }
};
using DatasetPtr = std::unique_ptr<GDALDataset, DatasetCloser>;

struct TransformDeleter
{
	void operator()(OGRCoordinateTransformation* ct) const
	{
		OGRCoordinateTransformation::DestroyCT(ct);
	}
};
using TransformPtr = std::unique_ptr<OGRCoordinateTransformation, TransformDeleter>;

std::string joined(const std::vector<std::string>& names)
{
	std::string s;
	for (const auto& n : names) s += (s.empty() ? "" : ",") + n;
	return s;
}

bool isCsv(const std::string& path)
{
	GDALDriverH drv = GDALIdentifyDriverEx(path.c_str(), GDAL_OF_VECTOR, nullptr, nullptr);
	return drv && std::string(GDALGetDriverShortName(drv)) == "CSV";
}

DatasetPtr openDataset(const std::string& path, const SurveyReadOptions& opt, GdalErrorCapture& gdal)
{
	std::error_code ec;
	if (!std::filesystem::exists(path, ec)) throw Error(path + ": cannot read survey: no such file");

	// The CSV open options would be warned about ("unsupported open option") by other
	// drivers, so they are passed only when the CSV driver is the one opening the file.
	const bool csv = isCsv(path);
	const std::string xs = "X_POSSIBLE_NAMES=" + joined(opt.csvXColumns);
	const std::string ys = "Y_POSSIBLE_NAMES=" + joined(opt.csvYColumns);
	const std::string gs = "GEOM_POSSIBLE_NAMES=" + joined(opt.csvGeometryColumns);
	std::vector<const char*> openOpts;
	if (csv)
	{
		if (!opt.csvXColumns.empty() && !opt.csvYColumns.empty())
		{
			openOpts.push_back(xs.c_str());
			openOpts.push_back(ys.c_str());
		}
		if (!opt.csvGeometryColumns.empty()) openOpts.push_back(gs.c_str());
	}
	openOpts.push_back(nullptr);

	DatasetPtr ds(static_cast<GDALDataset*>(GDALOpenEx(
		path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, openOpts.data(), nullptr)));
	if (!ds)
	{
		const std::string why = gdal.failureText();
		throw Error(
			path + ": cannot read survey: " +
			(why.empty() ? "not a vector format GDAL/OGR can open" : why));
	}
	// E.g. GeoJSON with an unknown "crs" name: GDAL reports it, then falls back to WGS84.
	gdal.throwIfFailed(path + ": error while opening the survey");
	return ds;
}

OGRLayer* selectLayer(GDALDataset& ds, const std::string& path, const std::string& wanted)
{
	if (ds.GetLayerCount() == 0) throw Error(path + ": no layer in the survey file");
	if (!wanted.empty())
	{
		OGRLayer* l = ds.GetLayerByName(wanted.c_str());
		if (!l) throw Error(path + ": no layer named '" + wanted + "'");
		return l;
	}
	std::vector<OGRLayer*> nonEmpty;
	for (int i = 0; i < ds.GetLayerCount(); ++i)
	{
		OGRLayer* l = ds.GetLayer(i);
		if (l && l->GetFeatureCount(TRUE) != 0) nonEmpty.push_back(l);
	}
	if (nonEmpty.size() > 1)
	{
		std::string names;
		for (auto* l : nonEmpty) names += std::string(names.empty() ? "" : ", ") + l->GetName();
		throw Error(path + ": several non-empty layers (" + names + "): choose one (survey configuration key 'layer')");
	}
	return nonEmpty.empty() ? ds.GetLayer(0) : nonEmpty.front();
}

// GDAL drops a CRS declaration it cannot read without an error (a GeoJSON "crs" member with an
// empty name, a Shapefile's garbage .prj): the layer then has no CRS, and the data would be
// taken as WGS84. Such a file declares a CRS all the same.
std::string unreadCrsDeclaration(const std::string& path)
{
	const std::filesystem::path p(path);
	std::string ext = p.extension().string();
	std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
	if (ext == ".shp")
	{
		for (const char* prj : {".prj", ".PRJ"})
		{
			auto sidecar = p;
			sidecar.replace_extension(prj);
			VSIStatBufL st;
			if (VSIStatL(sidecar.string().c_str(), &st) == 0) return sidecar.filename().string();
		}
		return {};
	}
	if (ext != ".geojson" && ext != ".json") return {};
	// A top-level "crs" member comes before "features" in every writer's output.
	VSILFILE* f = VSIFOpenL(path.c_str(), "rb");
	if (!f) return {};
	std::string head(1 << 16, '\0');
	head.resize(VSIFReadL(head.data(), 1, head.size(), f));
	VSIFCloseL(f);
	const auto crs = head.find("\"crs\"");
	const auto features = head.find("\"features\"");
	return crs != std::string::npos && (features == std::string::npos || crs < features) ? "its \"crs\" member"
																						 : std::string();
}

// The name of a GeoJSON "crs" member ({"type": "name", "properties": {"name": "..."}}), which
// GDAL replaces by WGS84 without a word when it is empty or PROJ cannot read it.
void checkGeoJsonCrsName(const std::string& path)
{
	std::string ext = std::filesystem::path(path).extension().string();
	std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
	if (ext != ".geojson" && ext != ".json") return;
	VSILFILE* f = VSIFOpenL(path.c_str(), "rb");
	if (!f) return;
	// The member is before or after the features: look at both ends of the file.
	constexpr std::size_t kWindow = 1 << 16;
	std::string text(kWindow, '\0');
	text.resize(VSIFReadL(text.data(), 1, kWindow, f));
	VSIFSeekL(f, 0, SEEK_END);
	const vsi_l_offset size = VSIFTellL(f);
	if (size > 2 * kWindow)
	{
		std::string tail(kWindow, '\0');
		VSIFSeekL(f, size - kWindow, SEEK_SET);
		tail.resize(VSIFReadL(tail.data(), 1, kWindow, f));
		text += "\n" + tail;
	}
	else if (size > kWindow)
	{
		std::string rest(size - kWindow, '\0');
		VSIFSeekL(f, kWindow, SEEK_SET);
		rest.resize(VSIFReadL(rest.data(), 1, rest.size(), f));
		text += rest;
	}
	VSIFCloseL(f);
	// A feature property may be called "crs" too, but not hold {"type": "name", "properties": {"name": ...}}.
	static const std::regex kName(
		R"re("crs"\s*:\s*\{\s*"type"\s*:\s*"name"\s*,\s*"properties"\s*:\s*\{\s*"name"\s*:\s*"([^"]*)")re");
	for (std::sregex_iterator it(text.begin(), text.end(), kName), end; it != end; ++it)
	{
		const std::string name = (*it)[1];
		OGRSpatialReference srs;
		if (name.empty() || srs.SetFromUserInput(name.c_str()) != OGRERR_NONE)
			throw Error(path + ": unknown CRS '" + name + "' in the \"crs\" member");
	}
}

/** Source CRS (declared, assumed or WGS84) with lon/lat (x/y) axis order. */
OGRSpatialReference sourceCrs(OGRLayer& layer, const std::string& path, const SurveyReadOptions& opt, bool& declared)
{
	OGRSpatialReference srs;
	const OGRSpatialReference* layerSrs = layer.GetSpatialRef();
	declared = layerSrs != nullptr;
	checkGeoJsonCrsName(path);
	if (!layerSrs)
		if (const auto what = unreadCrsDeclaration(path); !what.empty())
			throw Error(path + ": the CRS declared by " + what + " cannot be read (empty or not a CRS definition)");
	if (layerSrs)
		srs = *layerSrs;
	else if (!opt.assumedCrs.empty())
	{
		if (srs.SetFromUserInput(opt.assumedCrs.c_str()) != OGRERR_NONE)
			throw Error(path + ": unknown CRS '" + opt.assumedCrs + "' (assumed CRS option)");
	}
	else
		srs.importFromEPSG(4326);
	srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
	return srs;
}

void collectAttributes(OGRFeature& feat, SurveyFeature& out)
{
	const OGRFeatureDefn* defn = feat.GetDefnRef();
	for (int i = 0; i < defn->GetFieldCount(); ++i)
	{
		if (!feat.IsFieldSetAndNotNull(i)) continue;
		out.attributes[defn->GetFieldDefn(i)->GetNameRef()] = feat.GetFieldAsString(i);
	}
}

std::string fmt(double v)
{
	std::ostringstream ss;
	ss.precision(12);
	ss << v;
	return ss.str();
}

class FeatureConverter
{
   public:
	FeatureConverter(const Survey& survey, OGRCoordinateTransformation* ct, bool checkLonLat)
		: m_survey(survey), m_ct(ct), m_checkLonLat(checkLonLat)
	{
	}

	/** false: a geometry of another type, to be skipped (skipOthers); else it is an error. */
	bool convertGeometry(const OGRGeometry* g, SurveyFeature& f, const std::string& rawCoords, bool skipOthers) const
	{
		if (!g)
			m_survey.fail(
				f, "no geometry (missing or unreadable coordinates" +
					   (rawCoords.empty() ? std::string(")") : ", source values " + rawCoords + ")"));
		if (g->IsEmpty()) m_survey.fail(f, "empty geometry (no coordinates)");
		f.hasHeight = g->Is3D();
		switch (wkbFlatten(g->getGeometryType()))
		{
			case wkbPoint:
				f.kind = SurveyFeature::Kind::Points;
				f.parts.push_back({point(*g->toPoint(), f)});
				break;
			case wkbMultiPoint:
				f.kind = SurveyFeature::Kind::Points;
				for (const OGRPoint* p : *g->toMultiPoint())
				{
					if (p->IsEmpty()) m_survey.fail(f, "empty point in MultiPoint");
					f.parts.push_back({point(*p, f)});
				}
				break;
			case wkbLineString:
				f.kind = SurveyFeature::Kind::Lines;
				f.parts.push_back(line(*g->toLineString(), f));
				break;
			case wkbMultiLineString:
				f.kind = SurveyFeature::Kind::Lines;
				for (const OGRLineString* l : *g->toMultiLineString()) f.parts.push_back(line(*l, f));
				break;
			default:
				if (skipOthers) return false;
				m_survey.fail(
					f, std::string("unsupported geometry type ") + OGRGeometryTypeToName(g->getGeometryType()) +
						   " (expected Point, MultiPoint, LineString or MultiLineString; select the features with "
						   "the survey's where filter, or skip the others with other_geometries: skip)");
		}
		return true;
	}

   private:
	GeodeticPoint point(const OGRPoint& p, const SurveyFeature& f) const
	{
		return convert(p.getX(), p.getY(), p.Is3D() ? p.getZ() : 0.0, f);
	}

	std::vector<GeodeticPoint> line(const OGRLineString& l, const SurveyFeature& f) const
	{
		if (l.getNumPoints() < 2)
			m_survey.fail(f, "line with " + std::to_string(l.getNumPoints()) + " vertex (needs at least 2)");
		std::vector<GeodeticPoint> out;
		for (int i = 0; i < l.getNumPoints(); ++i) out.push_back(convert(l.getX(i), l.getY(i), l.getZ(i), f));
		return out;
	}

	GeodeticPoint convert(double x, double y, double z, const SurveyFeature& f) const
	{
		const std::string src = "(" + fmt(x) + ", " + fmt(y) + ")";
		if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
			m_survey.fail(f, "non-finite coordinate " + src);
		if (m_checkLonLat && (std::abs(x) > 180.0 || std::abs(y) > 90.0))
			m_survey.fail(
				f, "coordinate " + src +
					   " is not WGS84 lon/lat, and the file declares no CRS (declare it in the file or "
					   "set the survey's assumed CRS)");
		if (m_ct && (!m_ct->Transform(1, &x, &y, &z) || !std::isfinite(x) || !std::isfinite(y)))
			m_survey.fail(f, "coordinate " + src + " cannot be transformed to WGS84");
		if (std::abs(y) > 90.0 || std::abs(x) > 180.0)
			m_survey.fail(f, "coordinate " + src + " gives an invalid WGS84 position");
		return GeodeticPoint{y, x, z};
	}

	const Survey& m_survey;
	OGRCoordinateTransformation* m_ct;
	bool m_checkLonLat;
};

/** For messages about CSV rows without geometry: the raw values of the coordinate columns. */
std::string rawCoordinateValues(const SurveyFeature& f, const SurveyReadOptions& opt)
{
	std::string out;
	auto add = [&](const std::vector<std::string>& cols) {
		for (const auto& [k, v] : f.attributes)
			for (const auto& c : cols)
				if (strcasecmp(k.c_str(), c.c_str()) == 0) out += (out.empty() ? "" : ", ") + k + "='" + v + "'";
	};
	add(opt.csvXColumns);
	add(opt.csvYColumns);
	add(opt.csvGeometryColumns);
	return out;
}

/** The transformation of the source CRS to WGS84 lon/lat; none (null) if it is WGS84 already. */
TransformPtr toWgs84(OGRSpatialReference& src, const std::string& path, const Survey& survey, GdalErrorCapture& gdal)
{
	OGRSpatialReference wgs84;
	wgs84.importFromEPSG(4326);
	wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
	TransformPtr ct;
	const bool alreadyWgs84 = src.IsSame(&wgs84) == TRUE;
	if (!alreadyWgs84)
	{
		if (!src.IsGeographic() && !src.IsProjected())
			throw Error(path + ": CRS '" + survey.sourceCrs + "' is neither geographic nor projected: cannot georeference it");
		ct.reset(OGRCreateCoordinateTransformation(&src, &wgs84));
		if (!ct)
			throw Error(
				path + ": cannot transform CRS '" + survey.sourceCrs + "' to WGS84" +
				(gdal.failures().empty() ? std::string() : ": " + gdal.failureText()));
	}
	gdal.throwIfFailed(path + ": CRS '" + survey.sourceCrs + "'");
	return ct;
}

void applyWhereFilter(OGRLayer& layer, const std::string& path, const std::string& where, GdalErrorCapture& gdal)
{
	if (layer.SetAttributeFilter(where.c_str()) != OGRERR_NONE || !gdal.failures().empty())
		throw Error(
			path + ": invalid where filter \"" + where + "\"" +
			(gdal.failures().empty() ? std::string() : ": " + gdal.failureText()));
}

/** Every selected feature with a Point or LineString geometry into survey.features; the
 * others counted by geometry type (or an error, unless skipOtherGeometries). */
void readFeatures(OGRLayer& layer, const FeatureConverter& converter, const std::string& path,
	const SurveyReadOptions& opt, GdalErrorCapture& gdal, Survey& survey)
{
	layer.ResetReading();
	for (;;)
	{
		std::unique_ptr<OGRFeature> feat(layer.GetNextFeature());
		gdal.throwIfFailed(path + ": error while reading features");
		if (!feat) break;
		SurveyFeature f;
		f.fid = feat->GetFID();
		collectAttributes(*feat, f);
		if (!opt.nameAttribute.empty())
			if (auto n = f.attribute(opt.nameAttribute)) f.name = *n;
		++survey.selectedFeatures;
		if (converter.convertGeometry(feat->GetGeometryRef(), f, rawCoordinateValues(f, opt), opt.skipOtherGeometries))
			survey.features.push_back(std::move(f));
		else
			++survey.skippedGeometries[OGRGeometryTypeToName(feat->GetGeometryRef()->getGeometryType())];
	}
}

/** Why a survey has no usable feature: the filter selected none, all were other geometries, or
 * the layer is empty. */
[[noreturn]] void throwNoFeatures(const std::string& path, const SurveyReadOptions& opt, const Survey& survey)
{
	if (survey.selectedFeatures == 0 && !opt.where.empty())
		throw Error(
			path + ": the where filter \"" + opt.where + "\" selects none of the " +
			std::to_string(survey.layerFeatures) + " features of layer '" + survey.layerName + "'");
	if (!survey.skippedGeometries.empty())
	{
		std::string skipped;
		for (const auto& [type, n] : survey.skippedGeometries)
			skipped += (skipped.empty() ? "" : ", ") + std::to_string(n) + " " + type;
		throw Error(path + ": no Point or LineString feature (skipped: " + skipped + ")");
	}
	throw Error(path + ": empty survey (layer '" + survey.layerName + "' has no features)");
}
}  // namespace

Survey readSurvey(const std::string& path, const SurveyReadOptions& opt)
{
	ensureGdalRegistered();
	GdalErrorCapture gdal;

	DatasetPtr ds = openDataset(path, opt, gdal);
	OGRLayer* layer = selectLayer(*ds, path, opt.layer);

	Survey survey;
	survey.path = path;
	survey.layerName = layer->GetName();

	if (layer->GetGeomType() == wkbNone)
		throw Error(
			path + ": layer '" + survey.layerName + "' has no geometry (for CSV: no lon/lat columns among [" +
			joined(opt.csvXColumns) + "]/[" + joined(opt.csvYColumns) + "] and no WKT column among [" +
			joined(opt.csvGeometryColumns) + "])");

	OGRSpatialReference src = sourceCrs(*layer, path, opt, survey.crsDeclared);
	survey.sourceCrs = src.GetName() ? src.GetName() : "(unnamed CRS)";
	const TransformPtr ct = toWgs84(src, path, survey, gdal);

	// Without a declared or assumed CRS the data must look like lon/lat: UTM metres read as
	// degrees would otherwise pass unnoticed on a lucky range check.
	const bool checkLonLat = !survey.crsDeclared && opt.assumedCrs.empty();
	const FeatureConverter converter(survey, ct.get(), checkLonLat);

	survey.layerFeatures = static_cast<std::size_t>(std::max<GIntBig>(0, layer->GetFeatureCount()));
	if (!opt.where.empty())
	{
		survey.where = opt.where;
		applyWhereFilter(*layer, path, opt.where, gdal);
	}
	readFeatures(*layer, converter, path, opt, gdal, survey);
	if (survey.features.empty()) throwNoFeatures(path, opt, survey);
	survey.warnings = gdal.warnings();
	return survey;
}

}  // namespace spf
