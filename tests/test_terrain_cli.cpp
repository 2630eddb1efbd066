// granflow runout on real terrain end to end (the avaAlr example at 20 m, resampled through
// GDAL: the documented smoke size): maps in the DEM's georeference, the rasterised release volume,
// the mass balance with the nodata outflow, the path quantities; and the refusals of releases off
// the raster or on nodata and of analytic keys in a DEM scene.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "TestSupport.hpp"
#include "granflow/app/CsvTable.hpp"
#include "granflow/app/FileDigest.hpp"
#include "granflow/app/GeoRaster.hpp"
#include "granflow/app/Hdf5File.hpp"
#include "granflow/app/OutputStage.hpp"

using namespace granflow;
using namespace granflow::test;

namespace {
const std::string kExample = std::string(GRANFLOW_SOURCE_DIR) + "/examples/runout_avaAlr.toml";
const std::string kData = std::string(GRANFLOW_SOURCE_DIR) + "/examples/data/avaAlr";

std::map<std::string, double> summaryOf(const std::filesystem::path& file) {
  std::ifstream f(file);
  std::map<std::string, double> out;
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#' || line == "key,value") continue;
    const auto comma = line.find(',');
    out[line.substr(0, comma)] = std::stod(line.substr(comma + 1));
  }
  return out;
}

// A GeoJSON square (WGS84) of half-sides a, b degrees around (lon, lat).
std::filesystem::path squareRelease(const TempDir& d, const std::string& name, double lon, double lat, double a, double b) {
  const auto file = d / name;
  std::ofstream f(file);
  f.precision(15);
  f << "{\"type\": \"FeatureCollection\", \"features\": [{\"type\": \"Feature\", \"properties\": {\"thickness\": 2.0}, "
    << "\"geometry\": {\"type\": \"Polygon\", \"coordinates\": [[[" << lon - a << ", " << lat - b << "], [" << lon + a << ", "
    << lat - b << "], [" << lon + a << ", " << lat + b << "], [" << lon - a << ", " << lat + b << "], [" << lon - a << ", "
    << lat - b << "]]]}}]}\n";
  return file;
}
}  // namespace

TEST_CASE("granflow runout runs the avaAlr terrain example and writes georeferenced maps", "[cli][runout][terrain]") {
  TempDir d;
  const auto out = d / "run";
  const auto r = runGranflow("runout " + kExample + " --set output.dir=" + out.string() +
                             " --set output.figures=false --set grid.cell_size_m=20 --set run.t_end_s=30");
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.output, Catch::Contains("EPSG:31287") && Catch::Contains("resampled by GDAL"));
  const app::GeoField dem = app::readGeoRaster(kData + "/avaAlr.tif");
  for (const char* name : {"peak_depth", "peak_speed", "peak_pressure", "arrival_time", "deposit_depth"})
    for (const char* ext : {".tif", ".asc"}) {
      INFO(name << ext);
      REQUIRE(std::filesystem::exists(out / (std::string(name) + ext)));
      const app::GeoField m = app::readGeoRaster(out / (std::string(name) + ext));
      CHECK(m.geo.grid.dx == Approx(20.0));
      // GDAL keeps the DEM's upper-left corner when it resamples.
      CHECK(m.geo.grid.x0 == Approx(dem.geo.grid.x0).margin(1e-6));
      CHECK(m.geo.grid.y0 + m.geo.grid.ny * 20.0 == Approx(dem.geo.grid.y0 + dem.geo.grid.ny * 5.0).margin(1e-6));
      CHECK(m.geo.crsName() == dem.geo.crsName());
      CHECK(std::filesystem::exists(out / (std::string(name) + ".prj")));
    }
  const auto s = summaryOf(out / "summary.csv");
  // The release: the polygon's cells (centre inside) times 1.0 m times the cell area; within 10 %
  // of the polygon's area (4.09e4 m^2 by the shoelace formula) at 20 m cells.
  const app::GeoFeatures rel = app::readGeoFeatures(kData + "/REL/relAlr.shp", app::GeometryKind::Polygon, dem.geo.crsWkt);
  double area = 0.0;
  const auto& ring = rel.features.at(0).parts.at(0);
  for (std::size_t k = 0; k + 1 < ring.size(); ++k) area += 0.5 * (ring[k][0] * ring[k + 1][1] - ring[k + 1][0] * ring[k][1]);
  area = std::fabs(area);
  CHECK(area == Approx(4.09e4).epsilon(0.01));
  const double cells = s.at("release_volume_normal_m3") / 400.0;
  CHECK(cells == Approx(std::round(cells)).margin(1e-9));
  CHECK(s.at("release_volume_normal_m3") == Approx(area).epsilon(0.10));
  // True volume: h / cos(theta) over the cells, so larger on the 30-40 deg release slope.
  CHECK(s.at("release_volume_m3") / s.at("release_volume_normal_m3") > 1.1);
  CHECK(s.at("release_volume_m3") / s.at("release_volume_normal_m3") < 1.4);
  CHECK(std::fabs(s.at("volume_balance_error")) < 1e-12);
  CHECK(s.at("release_top_z_m") > 2200.0);  // the release lies at the top of the path
  CHECK(s.at("reach_along_m") > s.at("release_top_along_m"));
  CHECK(s.at("angle_of_reach_deg") > 15.0);
  CHECK(s.at("angle_of_reach_deg") < 45.0);
  // The peak-depth map: the release itself at least (1.0 m) where the release was.
  const app::GeoField peak = app::readGeoRaster(out / "peak_depth.tif");
  double top = 0.0;
  for (double v : peak.values)
    if (std::isfinite(v)) top = std::max(top, v);
  CHECK(top >= 1.0 - 1e-6);
  CHECK(std::filesystem::exists(out / "path_profile.csv"));
  app::Hdf5Reader h5(out / "runout.h5");
  CHECK_THAT(h5.stringAttribute("/terrain", "crs"), Catch::Contains("EPSG:31287"));
  CHECK_THAT(h5.stringAttribute("/terrain", "release"), Catch::Contains("centre lies inside"));
  // The inputs by digest: the DEM's bytes, the release shapefile with its sidecars.
  CHECK(h5.stringAttribute("/terrain", "dem_file_digest") == app::fileDigest(kData + "/avaAlr.tif"));
  CHECK_THAT(h5.stringAttribute("/terrain", "release_file_digest"), Catch::StartsWith("fnv1a64:"));
}

TEST_CASE("a terrain release off the raster, on nodata, or with analytic keys is refused", "[cli][runout][terrain]") {
  TempDir d;
  const std::string base = "runout " + kExample + " --set output.figures=false --set grid.cell_size_m=40 --set output.dir=" +
                           (d / "out").string();
  // West of the raster's edge (x < 255202 m).
  const auto off = squareRelease(d, "off.geojson", 11.4139173890774, 47.3168599176625, 0.002, 0.001);
  auto r = runGranflow(base + " --set release.file=" + off.string());
  CHECK(r.status == 2);
  CHECK_THAT(r.output, Catch::Contains("release.file") && Catch::Contains("leaves the DEM's grid"));
  // Inside the raster, on its nodata (west of the catchment).
  const auto hole = squareRelease(d, "hole.geojson", 11.4178854752763, 47.3169266173604, 0.0008, 0.0004);
  r = runGranflow(base + " --set release.file=" + hole.string());
  CHECK(r.status == 2);
  CHECK_THAT(r.output, Catch::Contains("release.file") && Catch::Contains("without data"));
  r = runGranflow(base + " --set topography.azimuth_deg=10");
  CHECK(r.status == 2);
  CHECK_THAT(r.output, Catch::Contains("topography.azimuth_deg") && Catch::Contains("is a DEM"));
  r = runGranflow(base + " --set topography.dem_file=" + (d / "none.tif").string());
  CHECK(r.status == 2);
  CHECK_THAT(r.output, Catch::Contains("topography.dem_file") && Catch::Contains("no such file"));
  CHECK_FALSE(std::filesystem::exists(d / "out" / "summary.csv"));
}

TEST_CASE("granflow compare on the terrain example: per-AR bands and exceedance maps", "[cli][compare][terrain]") {
  TempDir d;
  const auto out = d / "cmp";
  const auto r = runGranflow("compare " + std::string(GRANFLOW_SOURCE_DIR) + "/examples/compare_avaAlr.toml --set output.dir=" +
                             out.string() + " --set output.figures=false --set grid.cell_size_m=40 --set compare.samples=3 " +
                             "--set compare.ar_list=[1.0,3.0] --set run.t_end_s=200");
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.output, Catch::Contains("compare (2-D)") && Catch::Contains("10 runs"));
  // compare.csv: '#' comments, a header, one row per AR.
  std::ifstream f(out / "compare.csv");
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(f, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::vector<std::string> cells;
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (header.empty()) {
      header = cells;
    } else {
      rows.emplace_back();
      for (const auto& c : cells) rows.back().push_back(std::stod(c));
    }
  }
  REQUIRE(rows.size() == 2);
  const auto col = [&](const std::string& c, std::size_t row) {
    const auto it = std::find(header.begin(), header.end(), c);
    REQUIRE(it != header.end());
    return rows[row][static_cast<std::size_t>(it - header.begin())];
  };
  // Elongated particles stop sooner (paper: beta and theta1 rise with AR): AR 3 reaches less far
  // and at a steeper angle of reach than spheres.
  CHECK(col("reach_length_m", 1) < col("reach_length_m", 0));
  CHECK(col("angle_of_reach_deg", 1) > col("angle_of_reach_deg", 0));
  CHECK(col("reach_length_m_p05", 0) <= col("reach_length_m_p95", 0));
  // Beta held at the first AR's value is the first AR's own run, and moves AR 3's reach.
  CHECK(col("reach_length_m_beta_fixed", 0) == col("reach_length_m", 0));
  CHECK(col("beta", 1) > col("beta", 0));
  for (const char* ar : {"1.00", "3.00"}) {
    const app::GeoField e = app::readGeoRaster(out / ("exceedance_AR" + std::string(ar) + ".tif"));
    double lo = 1.0, hi = 0.0;
    for (double v : e.values)
      if (std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    CHECK(lo >= 0.0);
    CHECK(hi == Approx(1.0));  // every sample covers its own release
    CHECK(e.geo.crsName() == "MGI / Austria Lambert (EPSG:31287)");
  }
}

TEST_CASE("a release given as a thickness raster is warped onto the DEM's grid", "[cli][runout][terrain]") {
  TempDir d;
  // A 200 m x 200 m block of 2.0 m inside the avaAlr release area, on its own 10 m raster in the
  // DEM's CRS, with a margin of zeros.
  const app::GeoField dem = app::readGeoRaster(kData + "/avaAlr.tif");
  app::GeoGrid geo;
  geo.crsWkt = dem.geo.crsWkt;
  geo.grid = shallow::Grid2D{255820.0, 381440.0, 10.0, 10.0, 28, 28};
  std::vector<double> h(static_cast<std::size_t>(geo.grid.cells()), 0.0);
  for (int j = 4; j < 24; ++j)
    for (int i = 4; i < 24; ++i) h[static_cast<std::size_t>(geo.grid.index(i, j))] = 2.0;
  {
    app::OutputStage stage(d.path());
    app::writeGeoMaps(stage, "thickness", geo, h, {});
    stage.commit();
  }
  const auto out = d / "run";
  const auto r = runGranflow("runout " + kExample + " --set output.dir=" + out.string() + " --set output.figures=false " +
                             "--set grid.cell_size_m=20 --set run.t_end_s=1 --set release.shape=raster --set release.file=" +
                             (d / "thickness.tif").string());
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.output, Catch::Contains("thickness raster warped"));
  const auto s = summaryOf(out / "summary.csv");
  CHECK(s.at("release_volume_normal_m3") == Approx(2.0 * 200.0 * 200.0).epsilon(0.05));
}
