#include "granflow/app/GeoRaster.hpp"

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <memory>
#include <mutex>
#include <sstream>

#include <cpl_conv.h>
#include <cpl_error.h>
#include <gdal.h>
#include <gdal_priv.h>
#include <gdal_utils.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include "granflow/app/InputError.hpp"
#include "granflow/app/OutputStage.hpp"

namespace granflow::app {
namespace {

constexpr double kNoData = -9999.0;

void ensureGdal() {
  static std::once_flag once;
  std::call_once(once, [] {
    GDALAllRegister();
    // Errors become exceptions with the message, not lines on stderr.
    CPLSetErrorHandler(CPLQuietErrorHandler);
  });
}

std::string lastError() {
  const char* m = CPLGetLastErrorMsg();
  return m && *m ? std::string(m) : std::string("GDAL gave no reason");
}

struct DatasetCloser {
  void operator()(GDALDataset* d) const {
    if (d) GDALClose(GDALDataset::ToHandle(d));
  }
};
using Dataset = std::unique_ptr<GDALDataset, DatasetCloser>;

// argv for GDAL's utility option parsers.
struct Args {
  std::vector<std::string> items;
  std::vector<char*> argv() {
    std::vector<char*> a;
    for (auto& s : items) a.push_back(s.data());
    a.push_back(nullptr);
    return a;
  }
};

std::string num(double v) {
  std::ostringstream o;
  o << std::setprecision(17) << v;
  return o.str();
}

Dataset openRaster(const std::filesystem::path& file) {
  ensureGdal();
  if (!std::filesystem::exists(file)) throw InputError(file.string() + ": no such file");
  CPLErrorReset();
  GDALDataset* d = GDALDataset::FromHandle(GDALOpenEx(file.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr));
  if (!d) throw InputError(file.string() + ": not a raster GDAL can read (" + lastError() + ")");
  if (d->GetRasterCount() < 1) {
    GDALClose(GDALDataset::ToHandle(d));
    throw InputError(file.string() + ": the raster has no band");
  }
  return Dataset(d);
}

// Band 1 in granflow orientation (rows from the south), nodata as NaN.
GeoField fieldOf(GDALDataset& d, const std::filesystem::path& file) {
  double gt[6];
  if (d.GetGeoTransform(gt) != CE_None) throw InputError(file.string() + ": the raster has no georeference (geotransform)");
  if (gt[2] != 0.0 || gt[4] != 0.0) throw InputError(file.string() + ": the raster is rotated (geotransform terms 2, 4 non-zero); warp it north-up first");
  if (!(gt[1] > 0.0) || gt[5] == 0.0) throw InputError(file.string() + ": the raster's pixel size must be > 0 in x and non-zero in y");
  GeoField f;
  shallow::Grid2D& g = f.geo.grid;
  g.nx = d.GetRasterXSize();
  g.ny = d.GetRasterYSize();
  g.dx = gt[1];
  g.dy = std::fabs(gt[5]);
  g.x0 = gt[0];
  const bool northUp = gt[5] < 0.0;
  g.y0 = northUp ? gt[3] + g.ny * gt[5] : gt[3];
  if (const char* w = d.GetProjectionRef()) f.geo.crsWkt = w;
  GDALRasterBand* band = d.GetRasterBand(1);
  int hasNoData = 0;
  const double noData = band->GetNoDataValue(&hasNoData);
  std::vector<double> raw(static_cast<std::size_t>(g.cells()));
  CPLErrorReset();
  if (band->RasterIO(GF_Read, 0, 0, g.nx, g.ny, raw.data(), g.nx, g.ny, GDT_Float64, 0, 0) != CE_None)
    throw InputError(file.string() + ": cannot read band 1 (" + lastError() + ")");
  f.values.resize(raw.size());
  for (int r = 0; r < g.ny; ++r) {
    const int j = northUp ? g.ny - 1 - r : r;
    for (int i = 0; i < g.nx; ++i) {
      const double v = raw[static_cast<std::size_t>(r) * static_cast<std::size_t>(g.nx) + static_cast<std::size_t>(i)];
      const bool missing = !std::isfinite(v) || (hasNoData && (v == noData || (std::isnan(noData) && std::isnan(v))));
      f.values[static_cast<std::size_t>(g.index(i, j))] = missing ? std::nan("") : v;
    }
  }
  return f;
}

OGRSpatialReference traditional(const std::string& wkt) {
  OGRSpatialReference s;
  if (!wkt.empty()) s.importFromWkt(wkt.c_str());
  s.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return s;
}

// "name (AUTHORITY:code)" of a CRS, the code from PROJ's database when the CRS lacks one.
std::string crsNameOf(const OGRSpatialReference& s) {
  std::string name = s.GetName() ? s.GetName() : "unnamed CRS";
  const char* auth = s.GetAuthorityName(nullptr);
  const char* code = s.GetAuthorityCode(nullptr);
  if (auth && code) return name + " (" + auth + ":" + code + ")";
  // A CRS without its code (an ESRI .prj, as .asc grids carry): PROJ's database match, when one
  // candidate stands out (an ESRI name that differs from EPSG's scores 50 with equal parameters).
  int count = 0;
  int* confidence = nullptr;
  OGRSpatialReferenceH* matches = s.FindMatches(nullptr, &count, &confidence);
  if (count > 0 && confidence[0] >= 50 && (count == 1 || confidence[1] < confidence[0])) {
    const OGRSpatialReference* m = OGRSpatialReference::FromHandle(matches[0]);
    if (m->GetAuthorityName(nullptr) && m->GetAuthorityCode(nullptr))
      name += std::string(" (") + m->GetAuthorityName(nullptr) + ":" + m->GetAuthorityCode(nullptr) + ")";
  }
  OSRFreeSRSArray(matches);
  CPLFree(confidence);
  return name;
}

}  // namespace

std::string GeoGrid::crsName() const {
  if (crsWkt.empty()) return "no CRS";
  ensureGdal();
  OGRSpatialReference s;
  if (s.importFromWkt(crsWkt.c_str()) != OGRERR_NONE) return "unreadable CRS";
  return crsNameOf(s);
}

GeoField readGeoRaster(const std::filesystem::path& file, const RasterRequest& q) {
  Dataset src = openRaster(file);
  if (q.cellSize <= 0.0 && !q.window()) return fieldOf(*src, file);
  Args a;
  a.items = {"-of", "MEM"};
  if (q.window()) {
    double gt[6];
    if (src->GetGeoTransform(gt) == CE_None) {
      const double x0 = gt[0], x1 = gt[0] + src->GetRasterXSize() * gt[1];
      const double ya = gt[3], yb = gt[3] + src->GetRasterYSize() * gt[5];
      const double y0 = std::min(ya, yb), y1 = std::max(ya, yb);
      if (q.xMin < x0 - 1e-6 * gt[1] || q.xMax > x1 + 1e-6 * gt[1] || q.yMin < y0 - 1e-6 * gt[1] || q.yMax > y1 + 1e-6 * gt[1]) {
        std::ostringstream m;
        m << std::setprecision(12) << file.string() << ": the window x " << q.xMin << " .. " << q.xMax << ", y " << q.yMin << " .. "
          << q.yMax << " leaves the raster (x " << x0 << " .. " << x1 << ", y " << y0 << " .. " << y1 << ")";
        throw InputError(m.str());
      }
    }
    a.items.insert(a.items.end(), {"-projwin", num(q.xMin), num(q.yMax), num(q.xMax), num(q.yMin)});
  }
  if (q.cellSize > 0.0) a.items.insert(a.items.end(), {"-tr", num(q.cellSize), num(q.cellSize), "-r", q.resampling});
  auto argv = a.argv();
  GDALTranslateOptions* opts = GDALTranslateOptionsNew(argv.data(), nullptr);
  if (!opts) throw InputError(file.string() + ": bad resampling request (" + lastError() + ")");
  int usageError = 0;
  CPLErrorReset();
  Dataset out(GDALDataset::FromHandle(GDALTranslate("", GDALDataset::ToHandle(src.get()), opts, &usageError)));
  GDALTranslateOptionsFree(opts);
  if (!out) throw InputError(file.string() + ": GDAL could not crop or resample it (" + lastError() + ")");
  return fieldOf(*out, file);
}

GeoField warpOntoGrid(const std::filesystem::path& file, const GeoGrid& target) {
  Dataset src = openRaster(file);
  const auto& g = target.grid;
  Args a;
  a.items = {"-of", "MEM", "-te", num(g.x0), num(g.y0), num(g.x0 + g.nx * g.dx), num(g.y0 + g.ny * g.dy),
             "-ts", std::to_string(g.nx), std::to_string(g.ny), "-r", "bilinear", "-dstnodata", "nan"};
  const char* srcWkt = src->GetProjectionRef();
  if (!target.crsWkt.empty() && srcWkt && *srcWkt) a.items.insert(a.items.end(), {"-t_srs", target.crsWkt});
  auto argv = a.argv();
  GDALWarpAppOptions* opts = GDALWarpAppOptionsNew(argv.data(), nullptr);
  if (!opts) throw InputError(file.string() + ": bad warp request (" + lastError() + ")");
  GDALDatasetH in = GDALDataset::ToHandle(src.get());
  int usageError = 0;
  CPLErrorReset();
  Dataset out(GDALDataset::FromHandle(GDALWarp("", nullptr, 1, &in, opts, &usageError)));
  GDALWarpAppOptionsFree(opts);
  if (!out) throw InputError(file.string() + ": GDAL could not warp it onto the DEM's grid (" + lastError() + ")");
  GeoField f = fieldOf(*out, file);
  f.geo.crsWkt = target.crsWkt;
  return f;
}

GeoFeatures readGeoFeatures(const std::filesystem::path& file, GeometryKind kind, const std::string& targetWkt) {
  ensureGdal();
  if (!std::filesystem::exists(file)) throw InputError(file.string() + ": no such file");
  CPLErrorReset();
  Dataset d(GDALDataset::FromHandle(GDALOpenEx(file.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, nullptr, nullptr)));
  if (!d) throw InputError(file.string() + ": not a vector file OGR can read (" + lastError() + ")");
  if (d->GetLayerCount() < 1) throw InputError(file.string() + ": no layer");
  OGRLayer* layer = d->GetLayer(0);
  GeoFeatures out;
  const OGRSpatialReference target = traditional(targetWkt);
  std::unique_ptr<OGRCoordinateTransformation> transform;
  if (const OGRSpatialReference* s = layer->GetSpatialRef()) {
    OGRSpatialReference source(*s);
    source.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    out.sourceCrs = crsNameOf(source);
    if (!targetWkt.empty() && !source.IsSame(&target)) {
      transform.reset(OGRCreateCoordinateTransformation(&source, &target));
      if (!transform) throw InputError(file.string() + ": cannot reproject from " + out.sourceCrs + " to the DEM's CRS (" + lastError() + ")");
    }
  } else {
    out.sourceCrs = "none given (taken as the DEM's)";
  }
  layer->ResetReading();
  for (auto& feature : *layer) {
    OGRGeometry* geom = feature->GetGeometryRef();
    if (!geom) continue;
    std::unique_ptr<OGRGeometry> g(geom->clone());
    if (transform && g->transform(transform.get()) != OGRERR_NONE)
      throw InputError(file.string() + ": a feature could not be reprojected to the DEM's CRS");
    GeoFeature f;
    auto ring = [](const OGRSimpleCurve& c) {
      std::vector<std::array<double, 2>> r;
      for (int k = 0; k < c.getNumPoints(); ++k) r.push_back({c.getX(k), c.getY(k)});
      return r;
    };
    auto addPolygon = [&](const OGRPolygon& p) {
      if (p.getExteriorRing()) f.parts.push_back(ring(*p.getExteriorRing()));
      for (int k = 0; k < p.getNumInteriorRings(); ++k) f.parts.push_back(ring(*p.getInteriorRing(k)));
    };
    const OGRwkbGeometryType type = wkbFlatten(g->getGeometryType());
    if (kind == GeometryKind::Polygon) {
      if (type == wkbPolygon) addPolygon(*g->toPolygon());
      else if (type == wkbMultiPolygon)
        for (const OGRPolygon* p : *g->toMultiPolygon()) addPolygon(*p);
    } else {
      if (type == wkbLineString) f.parts.push_back(ring(*g->toLineString()));
      else if (type == wkbMultiLineString)
        for (const OGRLineString* l : *g->toMultiLineString()) f.parts.push_back(ring(*l));
    }
    if (f.parts.empty()) continue;
    for (int k = 0; k < feature->GetFieldCount(); ++k)
      f.attributes[feature->GetFieldDefnRef(k)->GetNameRef()] = feature->IsFieldSetAndNotNull(k) ? feature->GetFieldAsString(k) : "";
    out.features.push_back(std::move(f));
  }
  if (out.features.empty())
    throw InputError(file.string() + ": the first layer holds no " + (kind == GeometryKind::Polygon ? "polygon" : "line") + " feature");
  return out;
}

bool insideRings(const std::vector<std::vector<std::array<double, 2>>>& rings, double x, double y) {
  bool in = false;
  for (const auto& r : rings) {
    const std::size_t n = r.size();
    for (std::size_t a = 0, b = n - 1; a < n; b = a++) {
      const double ya = r[a][1], yb = r[b][1];
      if ((ya > y) != (yb > y)) {
        const double xc = r[a][0] + (y - ya) * (r[b][0] - r[a][0]) / (yb - ya);
        if (x < xc) in = !in;
      }
    }
  }
  return in;
}

void writeGeoMaps(OutputStage& stage, const std::string& name, const GeoGrid& geo, const std::vector<double>& values,
                  const std::map<std::string, std::string>& metadata) {
  ensureGdal();
  const auto& g = geo.grid;
  if (values.size() != static_cast<std::size_t>(g.cells())) throw InputError(name + ": map has the wrong size");
  // GDAL's rows, from the north.
  std::vector<float> rows(values.size());
  for (int r = 0; r < g.ny; ++r)
    for (int i = 0; i < g.nx; ++i) {
      const double v = values[static_cast<std::size_t>(g.index(i, g.ny - 1 - r))];
      rows[static_cast<std::size_t>(r) * static_cast<std::size_t>(g.nx) + static_cast<std::size_t>(i)] =
          std::isfinite(v) ? static_cast<float>(v) : static_cast<float>(kNoData);
    }
  {
    const std::filesystem::path tif = stage.stage(name + ".tif");
    GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
    if (!drv) throw InputError("GDAL has no GTiff driver");
    char** opts = nullptr;
    opts = CSLSetNameValue(opts, "COMPRESS", "DEFLATE");
    CPLErrorReset();
    Dataset d(drv->Create(tif.c_str(), g.nx, g.ny, 1, GDT_Float32, opts));
    CSLDestroy(opts);
    if (!d) throw InputError(tif.string() + ": cannot create GeoTIFF (" + lastError() + ")");
    double gt[6] = {g.x0, g.dx, 0.0, g.y0 + g.ny * g.dy, 0.0, -g.dy};
    d->SetGeoTransform(gt);
    if (!geo.crsWkt.empty()) d->SetProjection(geo.crsWkt.c_str());
    for (const auto& [k, v] : metadata) d->SetMetadataItem(k.c_str(), v.c_str());
    GDALRasterBand* band = d->GetRasterBand(1);
    band->SetNoDataValue(kNoData);
    if (band->RasterIO(GF_Write, 0, 0, g.nx, g.ny, rows.data(), g.nx, g.ny, GDT_Float32, 0, 0) != CE_None)
      throw InputError(tif.string() + ": cannot write (" + lastError() + ")");
    CPLErrorReset();
    d.reset();  // closing writes the file
    if (CPLGetLastErrorType() == CE_Failure || CPLGetLastErrorType() == CE_Fatal)
      throw InputError(tif.string() + ": cannot write (" + lastError() + ")");
  }
  {
    // ESRI ASCII grid: lower-left corner, rows from the north.
    std::ostringstream asc;
    asc << std::setprecision(15) << "ncols " << g.nx << "\nnrows " << g.ny << "\nxllcorner " << g.x0 << "\nyllcorner " << g.y0 << "\n";
    if (g.dx == g.dy) asc << "cellsize " << g.dx << "\n";
    else asc << "dx " << g.dx << "\ndy " << g.dy << "\n";
    asc << "NODATA_value " << kNoData << "\n" << std::setprecision(7);
    for (int r = 0; r < g.ny; ++r) {
      for (int i = 0; i < g.nx; ++i) asc << (i ? " " : "") << rows[static_cast<std::size_t>(r) * static_cast<std::size_t>(g.nx) + static_cast<std::size_t>(i)];
      asc << "\n";
    }
    stage.writeText(name + ".asc", asc.str());
    if (!geo.crsWkt.empty()) {
      OGRSpatialReference s;
      s.importFromWkt(geo.crsWkt.c_str());
      char* w = nullptr;
      const char* opts[] = {"FORMAT=WKT1_ESRI", nullptr};
      s.exportToWkt(&w, opts);
      stage.writeText(name + ".prj", std::string(w ? w : "") + "\n");
      CPLFree(w);
    }
  }
}

}  // namespace granflow::app
