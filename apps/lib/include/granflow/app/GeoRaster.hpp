#pragma once
// Rasters and vector files in their georeference, through GDAL/OGR (Debian libgdal-dev): a DEM
// read (optionally cropped and resampled) onto the solver's grid, a raster warped onto that
// grid, polygons and polylines reprojected to it, and result maps written back as GeoTIFF and
// ESRI ASCII grid (.asc + .prj) in the DEM's own georeference.
//
// Orientation: GDAL rows run from the top of the raster (north, for the usual negative pixel
// height) down; granflow's grid rows run from the south (j = 0) up. Reading flips, writing
// flips back, so a map written from a field read lands on the same ground.
#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "granflow/shallow/Grid2D.hpp"

namespace granflow::app {

class OutputStage;

/// A raster's grid (granflow orientation: x0, y0 the south-west corner) and its CRS as WKT
/// (empty: none given).
struct GeoGrid {
  shallow::Grid2D grid;
  std::string crsWkt;
  std::string crsName() const;  ///< e.g. "MGI / Austria Lambert (EPSG:31287)", or "no CRS"
};

struct GeoField {
  GeoGrid geo;
  std::vector<double> values;  ///< row-major from the south-west cell; NaN where there is no data
};

/// Crop and resampling of a DEM as read: window in the raster's coordinates (all zero: the whole
/// raster), cell size (0: the raster's own; else resampled by GDAL with `resampling`).
struct RasterRequest {
  double cellSize = 0.0;
  double xMin = 0.0, xMax = 0.0, yMin = 0.0, yMax = 0.0;
  bool window() const { return xMax > xMin && yMax > yMin; }
  std::string resampling = "average";
};

/// Reads band 1. Throws InputError naming the file on any failure (missing, not a raster, rotated,
/// window outside it...).
GeoField readGeoRaster(const std::filesystem::path& file, const RasterRequest& request = {});
/// Band 1 of `file` warped onto `target` (reprojected if its CRS differs), bilinear; cells it does
/// not cover are NaN.
GeoField warpOntoGrid(const std::filesystem::path& file, const GeoGrid& target);

/// A feature's rings (polygons: exterior then holes; lines: one part each) in the target CRS,
/// with its attributes as text.
struct GeoFeature {
  std::vector<std::vector<std::array<double, 2>>> parts;
  std::map<std::string, std::string> attributes;
};
struct GeoFeatures {
  std::vector<GeoFeature> features;
  std::string sourceCrs;  ///< the layer's CRS name ("none given": taken as the target's)
};
enum class GeometryKind { Polygon, Line };
/// Every feature of the first layer of an OGR data source (shapefile, GeoJSON, GeoPackage...),
/// reprojected to `targetWkt` in GDAL's traditional GIS axis order (x = easting, longitude).
/// Throws InputError naming the file if it holds no feature of the kind asked.
GeoFeatures readGeoFeatures(const std::filesystem::path& file, GeometryKind kind, const std::string& targetWkt);

/// Whether (x, y) lies inside a polygon given by its rings (even-odd rule: holes excluded).
bool insideRings(const std::vector<std::vector<std::array<double, 2>>>& rings, double x, double y);

/// Writes `values` (granflow orientation; NaN: no data) as `name`.tif and `name`.asc + `name`.prj
/// through the stage (temporary names, renamed at commit). Metadata go into the GeoTIFF's tags.
void writeGeoMaps(OutputStage& stage, const std::string& name, const GeoGrid& geo, const std::vector<double>& values,
                  const std::map<std::string, std::string>& metadata);

}  // namespace granflow::app
