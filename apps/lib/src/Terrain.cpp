#include "granflow/app/Terrain.hpp"

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "granflow/app/FileDigest.hpp"
#include "granflow/app/InputError.hpp"
#include "granflow/app/Scene.hpp"
#include "granflow/shallow/ShallowError.hpp"

namespace granflow::app {
namespace {

std::string fmt(double v, int precision = 6) {
  std::ostringstream o;
  o << std::setprecision(precision) << v;
  return o.str();
}

}  // namespace

std::vector<double> Terrain::withNoData(std::vector<double> v) const {
  const auto& g = geo.grid;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      if (!surface->hasData(i, j)) v[static_cast<std::size_t>(g.index(i, j))] = std::numeric_limits<double>::quiet_NaN();
  return v;
}

Terrain loadTerrain(const Scene& scene) {
  Terrain t;
  const std::filesystem::path dem = scene.inputPath("topography", "dem_file");
  if (dem.empty()) scene.fail("topography", "dem_file", "kind = \"raster\" needs a DEM (GeoTIFF, .asc or any raster GDAL reads)");
  t.demFile = dem.string();
  RasterRequest q;
  const bool anyEdge = scene.isSet("grid", "x_min_m") || scene.isSet("grid", "x_max_m") || scene.isSet("grid", "y_min_m") ||
                       scene.isSet("grid", "y_max_m");
  if (anyEdge) {
    for (const char* k : {"x_min_m", "x_max_m", "y_min_m", "y_max_m"})
      if (!scene.isSet("grid", k)) scene.fail("grid", k, "a crop of the DEM needs all four of x_min_m, x_max_m, y_min_m, y_max_m");
    q.xMin = scene.real("grid", "x_min_m");
    q.xMax = scene.real("grid", "x_max_m");
    q.yMin = scene.real("grid", "y_min_m");
    q.yMax = scene.real("grid", "y_max_m");
    if (!(q.xMax > q.xMin)) scene.fail("grid", "x_max_m", "must exceed x_min_m");
    if (!(q.yMax > q.yMin)) scene.fail("grid", "y_max_m", "must exceed y_min_m");
  }
  if (scene.isSet("grid", "cell_size_m")) q.cellSize = scene.real("grid", "cell_size_m");
  GeoField f;
  try {
    f = readGeoRaster(dem, q);
  } catch (const InputError& e) {
    scene.fail("topography", "dem_file", e.what());
  }
  const auto& g = f.geo.grid;
  if (g.nx < 8 || g.ny < 8)
    scene.fail(q.cellSize > 0.0 ? "grid" : "topography", q.cellSize > 0.0 ? "cell_size_m" : "dem_file",
               "the grid would have " + std::to_string(g.nx) + " x " + std::to_string(g.ny) + " cells (at least 8 x 8)");
  if (std::fabs(g.dx - g.dy) > 1e-9 * g.dx)
    scene.fail("grid", "cell_size_m", "the DEM's cells are " + fmt(g.dx) + " x " + fmt(g.dy) + " m; set cell_size_m to resample to square cells");
  t.geo = f.geo;
  t.inputDigests["dem"] = fileDigest(dem);
  std::ostringstream d;
  d << "raster DEM " << dem.filename().string() << " (" << f.geo.crsName() << "), " << g.nx << " x " << g.ny << " cells of "
    << fmt(g.dx) << " m";
  if (q.cellSize > 0.0) d << " (resampled by GDAL, average)";
  if (q.window()) d << ", cropped";
  t.demDescription = d.str();
  try {
    t.surface = std::make_shared<shallow::RasterSurface>(g, std::move(f.values), t.demDescription);
  } catch (const shallow::ShallowError& e) {
    scene.fail("topography", "dem_file", t.demFile + ": " + e.what());
  }
  t.depthThreshold = scene.real("maps", "depth_threshold_m");
  t.density = scene.real("maps", "density_kg_m3");
  return t;
}

std::vector<double> terrainRelease(const Scene& scene, Terrain& t) {
  const auto& g = t.geo.grid;
  const std::filesystem::path file = scene.inputPath("release", "file");
  const std::string& shape = scene.text("release", "shape");
  if (file.empty()) scene.fail("release", "file", "shape = \"" + shape + "\" needs a file");
  std::vector<double> h(static_cast<std::size_t>(g.cells()), 0.0);
  const double x1 = g.x0 + g.nx * g.dx, y1 = g.y0 + g.ny * g.dy;
  if (shape == "polygon") {
    GeoFeatures fs;
    try {
      fs = readGeoFeatures(file, GeometryKind::Polygon, t.geo.crsWkt);
    } catch (const InputError& e) {
      scene.fail("release", "file", e.what());
    }
    const double fixed = scene.real("release", "thickness_m");
    const std::string& attribute = scene.text("release", "thickness_attribute");
    std::size_t n = 0;
    for (const auto& f : fs.features) {
      ++n;
      double thickness = fixed;
      if (!(fixed > 0.0)) {
        const auto it = f.attributes.find(attribute);
        if (it == f.attributes.end() || it->second.empty())
          scene.fail("release", "thickness_attribute", file.string() + ": feature " + std::to_string(n) + " has no attribute \"" +
                                                           attribute + "\"; name another or set release.thickness_m");
        char* end = nullptr;
        thickness = std::strtod(it->second.c_str(), &end);
        if (end == it->second.c_str() || !(thickness > 0.0) || !std::isfinite(thickness))
          scene.fail("release", "thickness_attribute", file.string() + ": feature " + std::to_string(n) + ": \"" + attribute + "\" = \"" +
                                                           it->second + "\" is not a thickness > 0 m");
      }
      for (const auto& ring : f.parts)
        for (const auto& p : ring)
          if (p[0] < g.x0 || p[0] > x1 || p[1] < g.y0 || p[1] > y1)
            scene.fail("release", "file", file.string() + ": the release polygon leaves the DEM's grid (vertex " + fmt(p[0], 12) + ", " +
                                              fmt(p[1], 12) + " in " + t.geo.crsName() + ")");
      // Rasterisation rule: a cell belongs to the release when its centre lies inside the polygon.
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i)
          if (insideRings(f.parts, g.xc(i), g.yc(j))) {
            double& v = h[static_cast<std::size_t>(g.index(i, j))];
            if (v > 0.0)
              scene.fail("release", "file", file.string() + ": two release polygons overlap (at " + fmt(g.xc(i), 12) + ", " + fmt(g.yc(j), 12) + ")");
            v = thickness;
          }
      t.releaseRings.insert(t.releaseRings.end(), f.parts.begin(), f.parts.end());
    }
    std::ostringstream s;
    s << file.filename().string() << " (" << fs.features.size() << " polygon" << (fs.features.size() == 1 ? "" : "s") << ", CRS "
      << fs.sourceCrs << "), thickness " << (fixed > 0.0 ? fmt(fixed) + " m (release.thickness_m)" : "from attribute \"" + attribute + "\"")
      << "; a cell is released when its centre lies inside a polygon";
    t.releaseSource = s.str();
  } else {
    GeoField f;
    try {
      f = warpOntoGrid(file, t.geo);
    } catch (const InputError& e) {
      scene.fail("release", "file", e.what());
    }
    for (std::size_t k = 0; k < h.size(); ++k) {
      const double v = f.values[k];
      if (std::isfinite(v) && v < 0.0)
        scene.fail("release", "file", file.string() + ": a negative thickness (" + fmt(v) + " m)");
      h[k] = std::isfinite(v) ? v : 0.0;
    }
    t.releaseSource = file.filename().string() + ", thickness raster warped (bilinear) onto the DEM's grid";
  }
  t.inputDigests["release"] = fileDigest(file);
  int covered = 0;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double v = h[static_cast<std::size_t>(g.index(i, j))];
      if (!(v > 0.0)) continue;
      ++covered;
      if (!t.surface->hasData(i, j))
        scene.fail("release", "file", file.string() + ": the release covers a DEM cell without data (at " + fmt(g.xc(i), 12) + ", " +
                                          fmt(g.yc(j), 12) + ")");
      if (i < 2 || j < 2 || i >= g.nx - 2 || j >= g.ny - 2)
        scene.fail("release", "file", file.string() + ": the release reaches the edge of the DEM's grid");
    }
  if (covered < 16)
    scene.fail("release", "file", file.string() + ": the release covers " + std::to_string(covered) +
                                      " cells (at least 16): use a finer grid.cell_size_m");
  return h;
}

void terrainPath(const Scene& scene, Terrain& t, const std::vector<double>& h) {
  const auto& g = t.geo.grid;
  const std::filesystem::path file = scene.inputPath("maps", "path_file");
  if (!file.empty()) {
    GeoFeatures fs;
    try {
      fs = readGeoFeatures(file, GeometryKind::Line, t.geo.crsWkt);
    } catch (const InputError& e) {
      scene.fail("maps", "path_file", e.what());
    }
    std::vector<std::array<double, 2>> v;
    for (const auto& part : fs.features.front().parts) v.insert(v.end(), part.begin(), part.end());
    try {
      t.path = std::make_shared<shallow::PathLine>(std::move(v));
    } catch (const shallow::ShallowError& e) {
      scene.fail("maps", "path_file", file.string() + ": " + e.what());
    }
    t.pathSource = file.filename().string() + " (first line feature, CRS " + fs.sourceCrs + ")";
    t.inputDigests["path"] = fileDigest(file);
  } else {
    // From the highest release cell, down the steepest descent of the DEM, in steps of a cell.
    int top = -1;
    double zTop = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < h.size(); ++k)
      if (h[k] > 0.0) {
        const double z = t.surface->elevation(static_cast<int>(k % static_cast<std::size_t>(g.nx)), static_cast<int>(k / static_cast<std::size_t>(g.nx)));
        if (z > zTop) {
          zTop = z;
          top = static_cast<int>(k);
        }
      }
    const double x = g.xc(top % g.nx), y = g.yc(top / g.nx);
    try {
      t.path = std::make_shared<shallow::PathLine>(
          shallow::steepestDescentPath(*t.surface, x, y, g.dx, 2.0 * (g.nx * g.dx + g.ny * g.dy)));
    } catch (const shallow::ShallowError& e) {
      scene.fail("maps", "path_file", std::string("no path given, and ") + e.what() + " (the top of the release): give a path_file");
    }
    t.pathSource = "the steepest-descent line of the DEM from the top of the release (" + fmt(x, 12) + ", " + fmt(y, 12) + ")";
  }
  t.along.resize(static_cast<std::size_t>(g.cells()));
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) t.along[static_cast<std::size_t>(g.index(i, j))] = t.path->along(g.xc(i), g.yc(j));
}

}  // namespace granflow::app
