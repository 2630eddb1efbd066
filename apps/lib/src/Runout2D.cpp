#include "granflow/app/OutputLayout.hpp"
#include "granflow/app/Runout2D.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>

#include "granflow/app/CsvTable.hpp"
#include "granflow/app/Hdf5File.hpp"
#include "granflow/app/InputError.hpp"
#include "granflow/app/Interrupt.hpp"
#include "granflow/app/OutputStage.hpp"
#include "granflow/app/Progress.hpp"
#include "granflow/app/RunRecord.hpp"
#include "granflow/app/Scene.hpp"
#include "granflow/shallow/ShallowError.hpp"

namespace granflow::app {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
// A 2-D run keeps h, u, v per snapshot; beyond this many values it would not fit in memory.
constexpr double kMaxSnapshotValues2D = 5e8;

const std::vector<std::pair<const char*, const char*>>& oneDimensionalKeys() {
  static const std::vector<std::pair<const char*, const char*>> k{
      {"numerics", "cells"}, {"release", "volume_m2"}, {"run", "stations_m"}, {"run", "edge_volume_fraction"},
      {"topography", "profile_file"}};
  return k;
}

using KeyList = std::vector<std::pair<const char*, const char*>>;

// Keys of 2-D runs on analytic surfaces only.
const KeyList& analyticKeys() {
  static const KeyList k{{"release", "volume_m3"},         {"release", "center_across_m"},   {"release", "width_m"},
                         {"topography", "azimuth_deg"},    {"topography", "drop_m"},          {"topography", "chute_length_m"},
                         {"topography", "channel_radius_m"}, {"topography", "bowl_radius_x_m"}, {"topography", "bowl_radius_y_m"}};
  return k;
}

// Keys a raster DEM's run does not read although 1-D and analytic 2-D runs do.
const KeyList& notOnTerrainKeys() {
  static const KeyList k{{"release", "center_m"}, {"release", "length_m"}, {"run", "arrival_depth_fraction"},
                         {"topography", "slope_angle_deg"}, {"topography", "slope_length_m"},
                         {"topography", "transition_radius_m"}, {"topography", "runout_length_m"}};
  return k;
}

// Keys of 2-D runs on a raster DEM only.
const KeyList& terrainKeys() {
  static const KeyList k{{"topography", "dem_file"},         {"release", "file"},           {"release", "thickness_attribute"},
                         {"release", "thickness_m"},         {"maps", "depth_threshold_m"}, {"maps", "density_kg_m3"},
                         {"maps", "path_file"}};
  return k;
}

// Keys of every 2-D run.
const KeyList& gridKeys() {
  static const KeyList k{{"grid", "cell_size_m"}, {"grid", "x_min_m"},     {"grid", "x_max_m"},   {"grid", "y_min_m"},
                         {"grid", "y_max_m"},     {"grid", "tile_size"},   {"grid", "active_set"}};
  return k;
}

bool isTerrain(const Scene& scene) { return scene.text("topography", "kind") == "raster"; }

}  // namespace

bool isRunout2D(const Scene& scene) {
  const std::string& k = scene.text("topography", "kind");
  return k == "inclined_plane" || k == "parabolic_chute" || k == "bowl" || k == "raster";
}

void checkRunoutDimension(const Scene& scene, bool twoD) {
  const std::string& kind = scene.text("topography", "kind");
  const bool terrain = twoD && isTerrain(scene);
  auto refuse = [&](const KeyList& keys, const std::string& what, const std::string& because) {
    for (const auto& [s, k] : keys)
      if (scene.isSet(s, k)) scene.fail(s, k, what + ", but topography.kind = \"" + kind + "\" " + because + ": remove it");
  };
  if (twoD) {
    refuse(oneDimensionalKeys(), "a 1-D key", "is a 2-D surface");
    if (terrain) {
      refuse(analyticKeys(), "a key of analytic 2-D surfaces", "is a DEM");
      refuse(notOnTerrainKeys(), "a key of analytic surfaces (maps.depth_threshold_m sets the arrival depth on a DEM)", "is a DEM");
    }
    else refuse(terrainKeys(), "a key of 2-D runs on a raster DEM", "is an analytic surface");
  } else {
    refuse(analyticKeys(), "a 2-D key", "is a 1-D profile");
    refuse(terrainKeys(), "a 2-D key", "is a 1-D profile");
    refuse(gridKeys(), "a 2-D key", "is a 1-D profile");
  }
  const std::string& shape = scene.text("release", "shape");
  const std::string kindOfShape = shape == "elliptic_cap" || shape == "rectangle" ? "analytic"
                                  : shape == "polygon" || shape == "raster"       ? "terrain"
                                                                                   : "1-D";
  const std::string want = !twoD ? "1-D" : terrain ? "terrain" : "analytic";
  if (kindOfShape != want)
    scene.fail("release", "shape", "\"" + shape + "\" does not go with topography.kind = \"" + kind + "\": use " +
                                       (want == "1-D" ? "cap or box" : want == "terrain" ? "polygon or raster" : "elliptic_cap or rectangle"));
}

shallow::RunoutPath Runout2DScenario::path() const {
  if (terrain) {
    const std::shared_ptr<const Terrain> t = terrain;
    return shallow::RunoutPath{[t](double x, double y) {
      const auto& g = t->geo.grid;
      const int i = std::clamp(static_cast<int>(std::floor((x - g.x0) / g.dx)), 0, g.nx - 1);
      const int j = std::clamp(static_cast<int>(std::floor((y - g.y0) / g.dy)), 0, g.ny - 1);
      return t->along[static_cast<std::size_t>(g.index(i, j))];
    }};
  }
  const shallow::SurfaceFrame f = frame;
  return shallow::RunoutPath{[f](double x, double y) { return f.xi(x, y); }};
}

namespace {

// What every 2-D run shares once the grid and release are known: numerics, stopping, limits.
void finishScenario(const Scene& scene, Runout2DScenario& sc) {
  sc.active.tileSize = static_cast<int>(scene.integer("grid", "tile_size"));
  sc.active.enabled = scene.flag("grid", "active_set");
  sc.releaseMaxDepth = 0.0;
  for (double h : sc.releaseDepth) sc.releaseMaxDepth = std::max(sc.releaseMaxDepth, h);
  sc.physics.model.velocityEpsilon = 1e-8 * sc.releaseMaxDepth;
  sc.physics.time.absoluteTolerance = scene.real("numerics", "atol_fraction") * sc.releaseMaxDepth;
  sc.run = runoutStopping(scene);
  sc.snapshotValues = 3.0 * static_cast<double>(sc.grid.cells()) * (std::floor(sc.run.endTime / sc.run.outputInterval) + 2.0);
  if (sc.snapshotValues > kMaxSnapshotValues2D) {
    std::ostringstream msg;
    msg << std::setprecision(3) << "snapshots every " << sc.run.outputInterval << " s to t_end_s would keep "
        << sc.snapshotValues * 8.0 / 1e9 << " GB; allowed: output_interval_s >= "
        << 3.0 * static_cast<double>(sc.grid.cells()) * sc.run.endTime / kMaxSnapshotValues2D << " s on this grid";
    scene.fail("run", "output_interval_s", msg.str());
  }
}

RunoutPhysics physics2D(const Scene& scene) {
  RunoutPhysics p = runoutPhysics(scene);
  if (!shallow::isFixedStepMethod(p.time.method))
    scene.fail("numerics", "method", "2-D runs use ssprk3, ssprk2 or euler (the adaptive and regularised methods "
                                     "cannot follow the active set; docs/shallow-2d.md)");
  return p;
}

Runout2DScenario buildTerrainScenario(const Scene& scene) {
  Runout2DScenario sc;
  auto t = std::make_shared<Terrain>(loadTerrain(scene));
  sc.physics = physics2D(scene);
  sc.surface = t->surface;
  sc.grid = t->geo.grid;
  sc.releaseDepth = terrainRelease(scene, *t);
  const double dA = sc.grid.dx * sc.grid.dy;
  sc.releaseVolume = sc.releaseVolumeNormal = 0.0;
  for (int j = 0; j < sc.grid.ny; ++j)
    for (int i = 0; i < sc.grid.nx; ++i) {
      const double h = sc.releaseDepth[static_cast<std::size_t>(sc.grid.index(i, j))];
      if (!(h > 0.0)) continue;
      sc.releaseVolume += h * t->surface->at(sc.grid.xc(i), sc.grid.yc(j)).secTheta() * dA;
      sc.releaseVolumeNormal += h * dA;
    }
  terrainPath(scene, *t, sc.releaseDepth);
  sc.terrain = t;
  finishScenario(scene, sc);
  sc.run.coveredDepth = t->depthThreshold;
  return sc;
}

}  // namespace

Runout2DScenario buildRunout2DScenario(const Scene& scene) {
  checkRunoutDimension(scene, true);
  if (isTerrain(scene)) return buildTerrainScenario(scene);
  Runout2DScenario sc;
  const std::string& kind = scene.text("topography", "kind");
  sc.frame.azimuth = scene.real("topography", "azimuth_deg") * kDeg;
  try {
    if (kind == "inclined_plane") {
      const double theta = scene.real("topography", "slope_angle_deg") * kDeg;
      const double runout = scene.real("topography", "runout_length_m");
      const double xiBreak = runout > 0.0 ? scene.real("topography", "slope_length_m") * std::cos(theta)
                                          : std::numeric_limits<double>::infinity();
      sc.surface = std::make_shared<shallow::InclinedPlaneSurface>(theta, xiBreak, scene.real("topography", "transition_radius_m"),
                                                                   sc.frame);
    } else if (kind == "parabolic_chute") {
      const double r = scene.real("topography", "channel_radius_m");
      sc.surface = std::make_shared<shallow::ParabolicChuteSurface>(
          scene.real("topography", "drop_m"), scene.real("topography", "chute_length_m"),
          r > 0.0 ? r : std::numeric_limits<double>::infinity(), sc.frame);
    } else {
      sc.surface = std::make_shared<shallow::BowlSurface>(scene.real("topography", "bowl_radius_x_m"),
                                                          scene.real("topography", "bowl_radius_y_m"), sc.frame);
    }
  } catch (const shallow::ShallowError& e) {
    scene.fail("topography", "kind", e.what());
  }
  sc.physics = physics2D(scene);

  const double dx = scene.real("grid", "cell_size_m");
  const double x0 = scene.real("grid", "x_min_m"), x1 = scene.real("grid", "x_max_m");
  const double y0 = scene.real("grid", "y_min_m"), y1 = scene.real("grid", "y_max_m");
  if (!(x1 - x0 >= 4.0 * dx)) scene.fail("grid", "x_max_m", "must exceed x_min_m by at least 4 cells");
  if (!(y1 - y0 >= 4.0 * dx)) scene.fail("grid", "y_max_m", "must exceed y_min_m by at least 4 cells");
  const double nx = std::round((x1 - x0) / dx), ny = std::round((y1 - y0) / dx);
  if (nx * ny > 2e9) scene.fail("grid", "cell_size_m", "the grid would have " + std::to_string(nx * ny) + " cells (at most 2e9)");
  sc.grid = shallow::Grid2D{x0, y0, dx, dx, static_cast<int>(nx), static_cast<int>(ny)};

  // The release: an ellipse (or rectangle) in arc length s down the fall line from its centre
  // and distance eta across, thickness normal to the bed, scaled to volume_m3.
  const double sc0 = scene.real("release", "center_m"), eta0 = scene.real("release", "center_across_m");
  const double a = 0.5 * scene.real("release", "length_m"), b = 0.5 * scene.real("release", "width_m");
  const bool cap = scene.text("release", "shape") == "elliptic_cap";
  // Arc length along the fall line through the release centre, tabulated in xi.
  const double xiLo = std::min({sc.frame.xi(x0, y0), sc.frame.xi(x1, y0), sc.frame.xi(x0, y1), sc.frame.xi(x1, y1)});
  const double xiHi = std::max({sc.frame.xi(x0, y0), sc.frame.xi(x1, y0), sc.frame.xi(x0, y1), sc.frame.xi(x1, y1)});
  const int nTab = 4096;
  std::vector<double> sTab(nTab + 1, 0.0);
  const double dxi = (xiHi - xiLo) / nTab;
  auto slopeAt = [&](double xi) {
    const shallow::SurfacePoint p = sc.surface->at(sc.frame.x(xi, eta0), sc.frame.y(xi, eta0));
    return p.bx * std::cos(sc.frame.azimuth) + p.by * std::sin(sc.frame.azimuth);
  };
  for (int k = 1; k <= nTab; ++k) {
    const double d = slopeAt(xiLo + (k - 0.5) * dxi);
    sTab[static_cast<std::size_t>(k)] = sTab[static_cast<std::size_t>(k - 1)] + dxi * std::sqrt(1.0 + d * d);
  }
  // s = 0 at xi = 0 (the top of the fall line).
  auto arc = [&](double xi) {
    const double f = std::clamp((xi - xiLo) / dxi, 0.0, static_cast<double>(nTab));
    const int k = std::min(static_cast<int>(f), nTab - 1);
    return sTab[static_cast<std::size_t>(k)] + (f - k) * (sTab[static_cast<std::size_t>(k + 1)] - sTab[static_cast<std::size_t>(k)]);
  };
  const double sOrigin = arc(0.0);
  sc.releaseDepth.assign(static_cast<std::size_t>(sc.grid.cells()), 0.0);
  double raw = 0.0, rawNormal = 0.0;
  int covered = 0;
  bool touchesEdge = false;
  for (int j = 0; j < sc.grid.ny; ++j)
    for (int i = 0; i < sc.grid.nx; ++i) {
      const double x = sc.grid.xc(i), y = sc.grid.yc(j);
      const double s = (arc(sc.frame.xi(x, y)) - sOrigin - sc0) / a, e = (sc.frame.eta(x, y) - eta0) / b;
      const double r = s * s + e * e;
      double h = 0.0;
      if (cap) h = r < 1.0 ? 1.0 - r : 0.0;
      else h = std::fabs(s) <= 1.0 && std::fabs(e) <= 1.0 ? 1.0 : 0.0;
      if (!(h > 0.0)) continue;
      sc.releaseDepth[static_cast<std::size_t>(sc.grid.index(i, j))] = h;
      raw += h * sc.surface->at(x, y).secTheta();
      rawNormal += h;
      ++covered;
      if (i < 2 || j < 2 || i >= sc.grid.nx - 2 || j >= sc.grid.ny - 2) touchesEdge = true;
    }
  if (covered < 16)
    scene.fail("release", "length_m", "the release covers " + std::to_string(covered) +
                                          " cells (at least 16): enlarge it or reduce grid.cell_size_m");
  if (touchesEdge) scene.fail("release", "center_m", "the release reaches the edge of the grid: move it or enlarge [grid]");
  const double volume = scene.real("release", "volume_m3");
  const double dA = dx * dx;
  const double scale = volume / (raw * dA);
  for (double& h : sc.releaseDepth) h *= scale;
  sc.releaseVolume = volume;
  sc.releaseVolumeNormal = rawNormal * scale * dA;
  finishScenario(scene, sc);
  sc.run.coveredDepth = scene.real("run", "arrival_depth_fraction") * sc.releaseMaxDepth;
  return sc;
}

Runout2DResult runScenario2D(const Runout2DScenario& sc, bool showProgress) {
  const auto start = std::chrono::steady_clock::now();
  shallow::ShallowModel2D model(sc.grid, *sc.surface, *sc.physics.friction, sc.physics.model, sc.physics.scheme, sc.active);
  const std::vector<double> U0 = model.initialState(sc.releaseDepth);
  shallow::ErkIntegrator2D integ(model, U0, 0.0, sc.physics.time);
  const shallow::RunoutPath path = sc.path();
  Progress progress("runout", sc.run.endTime, "sim s");
  Runout2DResult r;
  r.record = shallow::runRunout2D(integ, sc.run, path, [&](double t, const shallow::FlowDiagnostics2D& d) {
    if (interruptSignal())
      throwIfInterrupted("the runout stopped at t = " + std::to_string(t) + " s; it keeps no checkpoint, so run it again. No output was written");
    if (!showProgress) return;
    progress.update(t, std::function<std::string()>([&] {
      std::ostringstream now;
      now << std::setprecision(4) << (sc.terrain ? "front along the path " : "front xi = ") << d.front << " m, volume " << d.volume / sc.releaseVolume * 100.0
          << " % of the release";
      if (d.outflow > 0.0) now << " (" << d.outflow / sc.releaseVolume * 100.0 << " % out)";
      now << ", max speed " << d.maxSpeed << " m/s, " << model.activeTileCount() << " of " << model.layout().tiles() << " tiles";
      return now.str();
    }));
  });
  progress.finish();
  std::vector<double> u, v;
  model.fields(integ.state(), r.finalDepth, u, v);
  r.summary = shallow::summarize2D(sc.grid, *sc.surface, path, r.record, sc.releaseDepth, r.finalDepth, sc.run.coveredDepth);
  r.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::string honestStops2D(const Runout2DResult& res) {
  const auto& s = res.summary;
  const auto& r = res.record;
  std::ostringstream m;
  m << std::setprecision(3) << restSentence(s.atRest, r.stopReason, s.stopTime, s.finalMaxSpeed, s.finalKineticFraction);
  if (s.lowerBound) {
    m << "; " << 100.0 * s.outflowFraction << " % of the release LEFT THE GRID from t = " << r.outflowStart << " s (";
    bool first = true;
    for (int k = 0; k < shallow::kBoundaries; ++k)
      if (r.outflowByBoundary[static_cast<std::size_t>(k)] > 1e-9 * r.volume.front()) {  // round-off aside
        m << (first ? "" : ", ") << shallow::boundaryName(static_cast<shallow::OutflowBoundary>(k)) << " "
          << 100.0 * r.outflowByBoundary[static_cast<std::size_t>(k)] / std::max(1e-300, r.volume.front()) << " %";
        first = false;
      }
    m << "): the runout is a lower bound (enlarge [grid])";
  }
  return m.str();
}

namespace {

// The XDMF sidecar: a temporal collection of 2-D co-rectilinear meshes whose attributes are
// hyperslabs of runout.h5's (time, ny, nx) snapshot datasets, and the peak maps.
std::string xdmf(const Runout2DScenario& sc, const Runout2DResult& res) {
  const auto& g = sc.grid;
  const std::size_t nt = res.record.snapshotTimes.size();
  std::ostringstream x;
  x << std::setprecision(12);
  x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
    << "<Grid Name=\"runout\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < nt; ++k) {
    x << "<Grid Name=\"t" << k << "\" GridType=\"Uniform\">\n<Time Value=\"" << res.record.snapshotTimes[k] << "\"/>\n"
      << "<Topology TopologyType=\"2DCoRectMesh\" Dimensions=\"" << g.ny + 1 << " " << g.nx + 1 << "\"/>\n"
      << "<Geometry GeometryType=\"ORIGIN_DXDY\">\n"
      << "<DataItem Format=\"XML\" Dimensions=\"2\">" << g.y0 << " " << g.x0 << "</DataItem>\n"
      << "<DataItem Format=\"XML\" Dimensions=\"2\">" << g.dy << " " << g.dx << "</DataItem>\n</Geometry>\n";
    for (const char* f : {"h", "u", "v"}) {
      x << "<Attribute Name=\"" << f << "\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
        << "<DataItem ItemType=\"HyperSlab\" Type=\"HyperSlab\" Dimensions=\"" << g.ny << " " << g.nx << "\">\n"
        << "<DataItem Format=\"XML\" Dimensions=\"3 3\">" << k << " 0 0 1 1 1 1 " << g.ny << " " << g.nx << "</DataItem>\n"
        << "<DataItem Format=\"HDF\" NumberType=\"Float\" Precision=\"8\" Dimensions=\"" << nt << " " << g.ny << " " << g.nx
        << "\">runout.h5:/snapshots/" << f << "</DataItem>\n</DataItem>\n</Attribute>\n";
    }
    for (const char* f : {"peak/depth", "peak/speed", "mesh/z"}) {
      std::string name(f);
      for (char& c : name)
        if (c == '/') c = '_';
      x << "<Attribute Name=\"" << name << "\" AttributeType=\"Scalar\" Center=\"Cell\">\n<DataItem Format=\"HDF\" NumberType=\"Float\" "
        << "Precision=\"8\" Dimensions=\"" << g.ny << " " << g.nx << "\">runout.h5:/" << f << "</DataItem>\n</Attribute>\n";
    }
    x << "</Grid>\n";
  }
  x << "</Grid>\n</Domain>\n</Xdmf>\n";
  return x.str();
}

std::vector<double> flatten(const std::vector<std::vector<double>>& v) {
  std::vector<double> out;
  for (const auto& a : v) out.insert(out.end(), a.begin(), a.end());
  return out;
}

}  // namespace

void writeMesh2D(Hdf5Writer& h5, const shallow::Grid2D& g, const shallow::Surface& surface) {
  std::vector<double> xs, ys, z, cosTheta, inside;
  for (int i = 0; i < g.nx; ++i) xs.push_back(g.xc(i));
  for (int j = 0; j < g.ny; ++j) ys.push_back(g.yc(j));
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const shallow::SurfacePoint p = surface.at(g.xc(i), g.yc(j));
      z.push_back(p.b);
      cosTheta.push_back(1.0 / p.secTheta());
      inside.push_back(surface.inside(g.xc(i), g.yc(j)) ? 1.0 : 0.0);
    }
  const unsigned long long ny = static_cast<unsigned long long>(g.ny), nx = static_cast<unsigned long long>(g.nx);
  h5.dataset("/mesh/x", xs);
  h5.dataset("/mesh/y", ys);
  h5.dataset("/mesh/z", z, {ny, nx});
  h5.dataset("/mesh/cos_theta", cosTheta, {ny, nx});
  h5.dataset("/mesh/inside", inside, {ny, nx});
  h5.attribute("/mesh", "cell_size_m", g.dx);
}

void writeRunout2D(OutputStage& stage, const Runout2DScenario& sc, const Runout2DResult& res, const RunRecord& record) {
  const auto& r = res.record;
  const auto& s = res.summary;
  const auto& g = sc.grid;
  const std::vector<std::pair<std::string, double>> summary{
      {"runout_distance_m", s.runoutDistance},
      {sc.terrain ? "front_initial_along_m" : "front_initial_xi_m", s.frontInitial},
      {sc.terrain ? "front_final_along_m" : "front_final_xi_m", s.frontFinal},            {"deposit_area_m2", s.depositArea},
      {"max_thickness_m", s.maxThickness},           {"com_travel_m", s.comTravel},
      {"release_top_along_m", s.releaseTopAlong},    {"release_top_z_m", s.releaseTopZ},
      {"reach_along_m", s.reachAlong},               {"reach_z_m", s.reachZ},
      {"reach_length_m", s.reachLength},             {"angle_of_reach_deg", s.angleOfReachDeg},
      {"com_drop_m", s.comDrop},                     {"travel_angle_deg", s.travelAngleDeg},
      {"deposit_volume_m3", s.depositVolume},        {"stop_time_s", s.stopTime},
      {"release_volume_m3", s.volume},               {"release_volume_normal_m3", s.volumeNormal},
      {"volume_balance_error", s.volumeError},       {"steps", static_cast<double>(r.statistics.steps)},
      {"rhs_evaluations", static_cast<double>(r.statistics.rhsEvaluations)}, {"resizes", static_cast<double>(r.resizes)},
      {"wall_time_s", res.wallSeconds},              {"at_rest", s.atRest ? 1.0 : 0.0},
      {"final_max_speed_m_s", s.finalMaxSpeed},      {"final_kinetic_energy_fraction", s.finalKineticFraction},
      {"outflow_fraction", s.outflowFraction},       {"outflow_start_s", r.outflowStart},
      {"outflow_west_m3", r.outflowByBoundary[0]},       {"outflow_east_m3", r.outflowByBoundary[1]},
      {"outflow_south_m3", r.outflowByBoundary[2]},      {"outflow_north_m3", r.outflowByBoundary[3]},
      {"outflow_outside_m3", r.outflowByBoundary[4]},
      {"runout_is_lower_bound", s.lowerBound ? 1.0 : 0.0}};
  {
    std::ostringstream csv;
    csv << record.csvComments() << "# granflow runout (2-D) summary\n"
        << "# stop reason: " << r.stopReason << "; law: " << sc.physics.friction->describe() << "\n"
        << "# " << honestStops2D(res) << "\n"
        << (sc.terrain ? "# DEM: " + sc.terrain->demDescription + "\n# release: " + sc.terrain->releaseSource +
                             "\n# path: " + sc.terrain->pathSource + "\n"
                       : std::string());
    if (sc.terrain)
      for (const auto& [what, digest] : sc.terrain->inputDigests) csv << "# " << what << " file: " << digest << "\n";
    csv
        << "# lengths in m (horizontal; " << (sc.terrain ? "along: arc length of the path" : "xi along the fall line")
        << "), thickness in m normal to the bed, volumes in m^3, areas in m^2 (horizontal); angle of reach: from the "
           "top of the release to the farthest point reached; travel angle: of the centre of mass\n"
        << "key,value\n" << std::setprecision(10);
    for (const auto& [k, v] : summary) csv << k << "," << v << "\n";
    stage.writeText("summary.csv", csv.str());
  }
  CsvWriter ts({"t", "front", "volume", "outflow", "kinetic_energy", "max_speed", "wet_area", "active_tiles"});
  record.write(ts);
  ts.comment("t in s; front: largest xi (m, horizontal along the fall line) of a cell deeper than the arrival depth; "
             "volume, outflow in m^3; kinetic energy per unit density in m^5/s^2; max speed along the bed in m/s; "
             "wet area in m^2 (horizontal)");
  for (std::size_t k = 0; k < r.time.size(); ++k)
    ts.row({r.time[k], r.front[k], r.volume[k], r.outflow[k], r.kineticEnergy[k], r.maxSpeed[k], r.wetArea[k],
            static_cast<double>(r.activeTiles[k])});
  stage.writeText("timeseries.csv", ts.str());

  const unsigned long long nt = r.snapshotTimes.size(), ny = static_cast<unsigned long long>(g.ny),
                           nx = static_cast<unsigned long long>(g.nx);
  Hdf5Writer h5(stage.stage("runout.h5"), runoutLayout2D());
  record.write(h5, "/");
  h5.attribute("/", "dimensions", 2.0);
  h5.attribute("/", "friction_law", sc.physics.friction->describe());
  h5.attribute("/", "surface", sc.surface->describe());
  h5.attribute("/", "stop_reason", r.stopReason);
  writeMesh2D(h5, g, *sc.surface);
  h5.dataset("/snapshots/t", r.snapshotTimes);
  h5.dataset("/snapshots/h", flatten(r.snapshotDepth), {nt, ny, nx});
  h5.dataset("/snapshots/u", flatten(r.snapshotU), {nt, ny, nx});
  h5.dataset("/snapshots/v", flatten(r.snapshotV), {nt, ny, nx});
  h5.dataset("/peak/depth", r.peakDepth, {ny, nx});
  h5.dataset("/peak/speed", r.peakSpeed, {ny, nx});
  h5.dataset("/initial/h", sc.releaseDepth, {ny, nx});
  h5.dataset("/deposit/h", res.finalDepth, {ny, nx});
  h5.dataset("/time_series/t", r.time);
  h5.dataset("/time_series/front", r.front);
  h5.dataset("/time_series/volume", r.volume);
  h5.dataset("/time_series/outflow", r.outflow);
  h5.dataset("/time_series/kinetic_energy", r.kineticEnergy);
  h5.dataset("/time_series/max_speed", r.maxSpeed);
  h5.dataset("/time_series/wet_area", r.wetArea);
  std::vector<double> tiles(r.activeTiles.begin(), r.activeTiles.end());
  h5.dataset("/time_series/active_tiles", tiles);
  h5.group("/summary");
  for (const auto& [k, v] : summary) h5.attribute("/summary", k, v);
  h5.attribute("/summary", "stop_reason", r.stopReason);
  h5.attribute("/summary", "note", honestStops2D(res));
  h5.group("/solver");
  h5.attribute("/solver", "method", std::string(shallow::timeMethodName(sc.physics.time.method)));
  h5.attribute("/solver", "cfl", sc.physics.time.cfl);
  h5.attribute("/solver", "tile_size", static_cast<double>(sc.active.tileSize));
  h5.attribute("/solver", "active_set", sc.active.enabled ? 1.0 : 0.0);
  h5.attribute("/solver", "steps", static_cast<double>(r.statistics.steps));
  h5.attribute("/solver", "rhs_evaluations", static_cast<double>(r.statistics.rhsEvaluations));
  h5.attribute("/solver", "min_step_s", r.statistics.minStep);
  h5.attribute("/solver", "max_step_s", r.statistics.maxStep);
  if (sc.terrain) writeTerrainData(h5, sc, res);
  h5.close();
  stage.writeText("runout.xdmf", xdmf(sc, res));
  if (sc.terrain) writeTerrainMaps(stage, sc, res, record);
}

}  // namespace granflow::app
