// The outputs of a 2-D run on a raster DEM that a hazard engineer puts beside other tools': maps
// in the DEM's own georeference and the profile along the path.
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "granflow/app/CsvTable.hpp"
#include "granflow/app/Hdf5File.hpp"
#include "granflow/app/OutputStage.hpp"
#include "granflow/app/RunRecord.hpp"
#include "granflow/app/Runout2D.hpp"

namespace granflow::app {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<double> peakPressureKPa(const Runout2DScenario& sc, const Runout2DResult& res) {
  std::vector<double> p(res.record.peakSpeed.size());
  for (std::size_t k = 0; k < p.size(); ++k) p[k] = sc.terrain->density * res.record.peakSpeed[k] * res.record.peakSpeed[k] / 1000.0;
  return p;
}

}  // namespace

void writeTerrainData(Hdf5Writer& h5, const Runout2DScenario& sc, const Runout2DResult& res) {
  const Terrain& t = *sc.terrain;
  const auto& g = t.geo.grid;
  const unsigned long long ny = static_cast<unsigned long long>(g.ny), nx = static_cast<unsigned long long>(g.nx);
  h5.dataset("/peak/pressure", peakPressureKPa(sc, res), {ny, nx});
  h5.dataset("/peak/arrival_time", res.record.arrivalTime, {ny, nx});
  h5.group("/terrain");
  h5.attribute("/terrain", "dem", t.demDescription);
  h5.attribute("/terrain", "dem_file", t.demFile);
  h5.attribute("/terrain", "crs_wkt", t.geo.crsWkt);
  h5.attribute("/terrain", "crs", t.geo.crsName());
  h5.attribute("/terrain", "release", t.releaseSource);
  h5.attribute("/terrain", "path", t.pathSource);
  h5.attribute("/terrain", "depth_threshold_m", t.depthThreshold);
  for (const auto& [what, digest] : t.inputDigests) h5.attribute("/terrain", what + "_file_digest", digest);
  h5.attribute("/terrain", "density_kg_m3", t.density);
  // Release outline: the rings' vertices, and where each ring starts.
  std::vector<double> rx, ry, start;
  for (const auto& ring : t.releaseRings) {
    start.push_back(static_cast<double>(rx.size()));
    for (const auto& p : ring) {
      rx.push_back(p[0]);
      ry.push_back(p[1]);
    }
  }
  if (!rx.empty()) {
    h5.dataset("/terrain/release_x", rx);
    h5.dataset("/terrain/release_y", ry);
    h5.dataset("/terrain/release_ring_start", start);
  }
  std::vector<double> px, py;
  for (const auto& p : t.path->vertices()) {
    px.push_back(p[0]);
    py.push_back(p[1]);
  }
  h5.dataset("/terrain/path_x", px);
  h5.dataset("/terrain/path_y", py);
  h5.dataset("/terrain/along", t.along, {ny, nx});
}

void writeTerrainMaps(OutputStage& stage, const Runout2DScenario& sc, const Runout2DResult& res, const RunRecord& record) {
  const Terrain& t = *sc.terrain;
  const auto& g = t.geo.grid;
  std::map<std::string, std::string> meta = record.fields();
  meta.erase("scene");  // the resolved scene is in runout.h5 and log.txt; tags stay short
  meta["friction_law"] = sc.physics.friction->describe();
  meta["dem"] = t.demDescription;
  meta["release"] = t.releaseSource;
  for (const auto& [what, digest] : t.inputDigests) meta[what + "_file_digest"] = digest;
  std::ostringstream thr;
  thr << t.depthThreshold;
  meta["depth_threshold_m"] = thr.str();
  auto map = [&](const std::string& name, const std::vector<double>& v, const std::string& what) {
    std::map<std::string, std::string> m = meta;
    m["quantity"] = what;
    writeGeoMaps(stage, name, t.geo, t.withNoData(v), m);
  };
  map("peak_depth", res.record.peakDepth, "largest flow thickness over the run, m, normal to the bed");
  map("peak_speed", res.record.peakSpeed, "largest speed along the bed while h > depth_threshold_m, m/s");
  map("peak_pressure", peakPressureKPa(sc, res), "largest rho u^2, kPa, rho = " + std::to_string(t.density) + " kg/m^3");
  map("arrival_time", res.record.arrivalTime, "first time h > depth_threshold_m, s (no data: never reached)");
  map("deposit_depth", res.finalDepth, "thickness at the end of the run, m, normal to the bed");

  // The profile along the path: per path bin of one cell, the bed under the path and the largest
  // peak and deposit depths across the flow (the cells whose nearest path point falls in the bin).
  const double ds = g.dx;
  const int bins = static_cast<int>(std::ceil(t.path->length() / ds)) + 1;
  std::vector<double> peakAcross(static_cast<std::size_t>(bins), 0.0), depositAcross(static_cast<std::size_t>(bins), 0.0);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const std::size_t k = static_cast<std::size_t>(g.index(i, j));
      const int b = static_cast<int>(std::lround(t.along[k] / ds));
      if (b < 0 || b >= bins) continue;
      peakAcross[static_cast<std::size_t>(b)] = std::max(peakAcross[static_cast<std::size_t>(b)], res.record.peakDepth[k]);
      depositAcross[static_cast<std::size_t>(b)] = std::max(depositAcross[static_cast<std::size_t>(b)], res.finalDepth[k]);
    }
  CsvWriter csv({"s", "x", "y", "z", "peak_depth_on_path", "peak_depth_across", "deposit_depth_across", "peak_speed_on_path"});
  record.write(csv);
  csv.comment("path: " + t.pathSource);
  csv.comment("s: horizontal arc length along the path (m); x, y in the DEM's CRS (" + t.geo.crsName() +
              "); z: bed elevation (m); depths in m normal to the bed (on_path: the cell under the path point; across: the "
              "largest over the cells nearest this stretch of path); speed in m/s");
  for (int b = 0; b < bins; ++b) {
    const double s = std::min(b * ds, t.path->length());
    const auto p = t.path->point(s);
    const int i = static_cast<int>(std::floor((p[0] - g.x0) / g.dx)), j = static_cast<int>(std::floor((p[1] - g.y0) / g.dy));
    const bool on = i >= 0 && j >= 0 && i < g.nx && j < g.ny;
    const std::size_t k = on ? static_cast<std::size_t>(g.index(i, j)) : 0;
    const bool data = on && t.surface->hasData(i, j);
    csv.row({s, p[0], p[1], data ? t.surface->at(p[0], p[1]).b : kNaN, data ? res.record.peakDepth[k] : kNaN,
             peakAcross[static_cast<std::size_t>(b)], depositAcross[static_cast<std::size_t>(b)], data ? res.record.peakSpeed[k] : kNaN});
  }
  stage.writeText("path_profile.csv", csv.str());
}

}  // namespace granflow::app
