// GDAL/OGR input and output of 2-D runs on terrain: rasters the test writes itself are read onto
// the solver's grid with the right orientation and nodata, result maps carry the input's
// georeference (GeoTIFF and .asc + .prj), and a GeoJSON release in WGS84 lands where it should
// on a projected DEM.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>

#include <gdal.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include "TestSupport.hpp"
#include "granflow/app/FileDigest.hpp"
#include "granflow/app/GeoRaster.hpp"
#include "granflow/app/InputError.hpp"
#include "granflow/app/OutputStage.hpp"
#include "granflow/shallow/RasterSurface.hpp"

using namespace granflow;
using namespace granflow::test;

namespace {

std::string epsgWkt(int code) {
  OGRSpatialReference s;
  s.importFromEPSG(code);
  char* w = nullptr;
  s.exportToWkt(&w);
  std::string t = w;
  CPLFree(w);
  return t;
}

// An asymmetric bed: z = 1000 + 2 x' + 7 y' (x', y' from the lower-left corner), so a flipped
// or transposed read changes the values.
double bed(double xr, double yr) { return 1000.0 + 2.0 * xr + 7.0 * yr; }

}  // namespace

TEST_CASE("an ESRI ASCII grid is read south row first, with its corner and nodata", "[terrain][gdal]") {
  TempDir d;
  const auto asc = d / "dem.asc";
  // 5 columns, 4 rows of 10 m, lower-left corner (1000, 2000); text rows run from the north.
  std::ofstream f(asc);
  f << "ncols 5\nnrows 4\nxllcorner 1000\nyllcorner 2000\ncellsize 10\nNODATA_value -9999\n";
  for (int r = 0; r < 4; ++r) {
    const int j = 3 - r;  // row from the south
    for (int i = 0; i < 5; ++i) f << (i == 4 && j == 0 ? -9999.0 : bed(10.0 * i + 5.0, 10.0 * j + 5.0)) << " ";
    f << "\n";
  }
  f.close();
  const app::GeoField g = app::readGeoRaster(asc);
  CHECK(g.geo.grid.nx == 5);
  CHECK(g.geo.grid.ny == 4);
  CHECK(g.geo.grid.x0 == Approx(1000.0));
  CHECK(g.geo.grid.y0 == Approx(2000.0));
  CHECK(g.geo.grid.dx == Approx(10.0));
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 5; ++i) {
      const double v = g.values[static_cast<std::size_t>(g.geo.grid.index(i, j))];
      if (i == 4 && j == 0) CHECK(std::isnan(v));
      else CHECK(v == Approx(bed(g.geo.grid.xc(i) - 1000.0, g.geo.grid.yc(j) - 2000.0)));
    }
  // The surface: the plane's gradient exactly, the nodata cell outside the domain.
  shallow::RasterSurface s(g.geo.grid, g.values, "test");
  const shallow::SurfacePoint p = s.at(g.geo.grid.xc(2), g.geo.grid.yc(1));
  CHECK(p.bx == Approx(2.0));
  CHECK(p.by == Approx(7.0));
  CHECK(p.bxx == Approx(0.0).margin(1e-12));
  CHECK(s.inside(g.geo.grid.xc(2), g.geo.grid.yc(1)));
  CHECK_FALSE(s.inside(g.geo.grid.xc(4), g.geo.grid.yc(0)));
  CHECK_FALSE(s.inside(999.0, 2001.0));  // off the raster
  // Next to the hole the gradient is one-sided, still the plane's.
  CHECK(s.at(g.geo.grid.xc(3), g.geo.grid.yc(0)).bx == Approx(2.0));
  CHECK(s.insideCells() == 19);
}

TEST_CASE("maps written as GeoTIFF and .asc + .prj carry the DEM's georeference", "[terrain][gdal]") {
  TempDir d;
  app::GeoGrid geo;
  geo.grid = shallow::Grid2D{255200.0, 377300.0, 5.0, 5.0, 7, 3};
  geo.crsWkt = epsgWkt(31287);
  std::vector<double> v(21);
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 7; ++i) v[static_cast<std::size_t>(geo.grid.index(i, j))] = 0.25 * i + 10.0 * j;
  v[static_cast<std::size_t>(geo.grid.index(6, 2))] = std::nan("");
  {
    app::OutputStage stage(d.path());
    app::writeGeoMaps(stage, "peak_depth", geo, v, {{"quantity", "test field, m"}});
    stage.commit();
  }
  for (const char* name : {"peak_depth.tif", "peak_depth.asc"}) {
    INFO(name);
    const app::GeoField back = app::readGeoRaster(d / name);
    CHECK(back.geo.grid.nx == 7);
    CHECK(back.geo.grid.ny == 3);
    CHECK(back.geo.grid.x0 == Approx(255200.0));
    CHECK(back.geo.grid.y0 == Approx(377300.0));
    CHECK(back.geo.grid.dx == Approx(5.0));
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (std::isnan(v[k])) CHECK(std::isnan(back.values[k]));
      else CHECK(back.values[k] == Approx(v[k]).epsilon(1e-6));
    }
    // The CRS: the GeoTIFF's keys and the .prj (ESRI WKT, identified by PROJ's database) both
    // give EPSG:31287.
    CHECK(back.geo.crsName() == "MGI / Austria Lambert (EPSG:31287)");
  }
  CHECK(std::filesystem::exists(d / "peak_depth.prj"));
  // Metadata travel in the GeoTIFF's tags.
  GDALDataset* ds = GDALDataset::FromHandle(GDALOpen((d / "peak_depth.tif").c_str(), GA_ReadOnly));
  REQUIRE(ds);
  CHECK(std::string(ds->GetMetadataItem("quantity")) == "test field, m");
  GDALClose(GDALDataset::ToHandle(ds));
  // No temporaries left.
  for (const auto& e : std::filesystem::directory_iterator(d.path())) CHECK(e.path().filename().string()[0] != '.');
}

TEST_CASE("a GeoJSON polygon in WGS84 is reprojected onto a projected DEM in GIS axis order", "[terrain][gdal]") {
  TempDir d;
  // (256000, 380000) in EPSG:31287 is lon 11.4276318, lat 47.3035893 (gdaltransform, PROJ 9).
  const double lon = 11.4276317965497, lat = 47.3035893108014;
  const auto file = d / "release.geojson";
  std::ofstream f(file);
  f.precision(15);
  const double a = 0.0004, b = 0.0003;
  f << "{\"type\": \"FeatureCollection\", \"features\": [{\"type\": \"Feature\", \"properties\": {\"thickness\": 1.5}, "
    << "\"geometry\": {\"type\": \"Polygon\", \"coordinates\": [[[" << lon - a << ", " << lat - b << "], [" << lon + a << ", "
    << lat - b << "], [" << lon + a << ", " << lat + b << "], [" << lon - a << ", " << lat + b << "], [" << lon - a << ", "
    << lat - b << "]]]}}]}\n";
  f.close();
  const app::GeoFeatures fs = app::readGeoFeatures(file, app::GeometryKind::Polygon, epsgWkt(31287));
  REQUIRE(fs.features.size() == 1);
  CHECK(fs.features[0].attributes.at("thickness") == "1.5");
  const auto& ring = fs.features[0].parts.at(0);
  double cx = 0.0, cy = 0.0;
  for (std::size_t k = 0; k + 1 < ring.size(); ++k) {
    cx += ring[k][0] / 4.0;
    cy += ring[k][1] / 4.0;
  }
  CHECK(cx == Approx(256000.0).margin(0.5));
  CHECK(cy == Approx(380000.0).margin(0.5));
  // 0.0004 deg of longitude at 47.3 N is about 30 m, 0.0003 deg of latitude about 33 m.
  CHECK(ring[1][0] - ring[0][0] == Approx(60.3).margin(1.5));
  CHECK(ring[2][1] - ring[1][1] == Approx(66.7).margin(1.5));
  CHECK(app::insideRings(fs.features[0].parts, 256000.0, 380000.0));
  CHECK_FALSE(app::insideRings(fs.features[0].parts, 256040.0, 380000.0));
  CHECK_THAT(fs.sourceCrs, Catch::Contains("WGS 84"));
}

TEST_CASE("unreadable rasters and vector files are refused with the file's name", "[terrain][gdal]") {
  TempDir d;
  const auto bad = d / "not_a_dem.tif";
  std::ofstream(bad) << "hello\n";
  CHECK_THROWS_WITH(app::readGeoRaster(bad), Catch::Contains("not_a_dem.tif") && Catch::Contains("not a raster"));
  CHECK_THROWS_WITH(app::readGeoRaster(d / "missing.tif"), Catch::Contains("missing.tif: no such file"));
  CHECK_THROWS_WITH(app::readGeoFeatures(bad, app::GeometryKind::Polygon, ""), Catch::Contains("not_a_dem.tif"));
}

TEST_CASE("input files are recorded by an FNV-1a digest, a shapefile with its sidecars", "[terrain]") {
  TempDir d;
  std::ofstream(d / "a.txt") << "a";
  // The FNV-1a 64-bit test vector: "a" -> af63dc4c8601ec8c.
  CHECK(app::fileDigest(d / "a.txt") == "fnv1a64:af63dc4c8601ec8c, 1 bytes");
  std::ofstream(d / "r.shp") << "a";
  const std::string alone = app::fileDigest(d / "r.shp");
  std::ofstream(d / "r.dbf") << "attributes";
  CHECK(app::fileDigest(d / "r.shp") != alone);  // the attributes (thickness) are part of it
  CHECK_THAT(app::fileDigest(d / "r.shp"), Catch::EndsWith(", 11 bytes"));
  CHECK_THROWS_WITH(app::fileDigest(d / "none.tif"), Catch::Contains("none.tif: cannot read"));
}
