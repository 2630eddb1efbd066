#pragma once
// A 2-D scene on real terrain (topography.kind = "raster"): the DEM read through GDAL onto the
// solver's grid, the release rasterised from polygons or warped from a thickness raster, and the
// path along which runout is measured. docs/terrain.md describes the rules.
#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "granflow/app/GeoRaster.hpp"
#include "granflow/shallow/PathLine.hpp"
#include "granflow/shallow/RasterSurface.hpp"

namespace granflow::app {

class Scene;

struct Terrain {
  GeoGrid geo;  ///< the solver's grid in the DEM's georeference
  std::shared_ptr<const shallow::RasterSurface> surface;
  std::string demFile, demDescription;  ///< the file, and what was done to it (crop, resampling)
  /// fileDigest of each input, for the record: "dem", "release", "path" (when a file).
  std::map<std::string, std::string> inputDigests;
  // The release.
  std::string releaseSource;                                  ///< file, rule, thickness
  std::vector<std::vector<std::array<double, 2>>> releaseRings;  ///< polygon outlines in the DEM's CRS
  // The path.
  std::shared_ptr<const shallow::PathLine> path;
  std::string pathSource;
  std::vector<double> along;  ///< per cell: path.along at its centre (m), looked up by the run
  double depthThreshold = 0.05, density = 200.0;
  /// A field (per cell) with NaN, GeoTIFF's nodata, on the cells outside the domain.
  std::vector<double> withNoData(std::vector<double> field) const;
};

/// topography.dem_file with [grid]'s crop and cell size. Throws InputError naming the key.
Terrain loadTerrain(const Scene& scene);
/// The release thickness per cell (normal to the bed, m) from [release] (shape polygon or raster),
/// with the rule stated in terrain.releaseSource. Refuses a release on nodata or off the raster.
std::vector<double> terrainRelease(const Scene& scene, Terrain& terrain);
/// maps.path_file, or the steepest-descent line from the top of the release; fills path, along.
void terrainPath(const Scene& scene, Terrain& terrain, const std::vector<double>& releaseDepth);

}  // namespace granflow::app
