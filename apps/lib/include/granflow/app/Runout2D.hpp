#pragma once
// A 2-D runout scene ([topography] with a 2-D kind, [grid], [release] with a 2-D shape) turned
// into the 2-D solver's objects, run, and written: runout.h5 (+ runout.xdmf for ParaView),
// summary.csv, timeseries.csv. docs/shallow-2d.md describes the model, docs/runout-output.md
// the files.
#include <memory>
#include <string>
#include <vector>

#include "granflow/app/RunoutScenario.hpp"
#include "granflow/app/Terrain.hpp"
#include "granflow/shallow/RunoutSimulation2D.hpp"
#include "granflow/shallow/Surface.hpp"

namespace granflow::app {

class OutputStage;
class RunRecord;
class Scene;

/// topography.kind names a 2-D surface.
bool isRunout2D(const Scene& scene);
/// A 1-D scene must not set 2-D keys, nor a 2-D scene 1-D ones: throws InputError naming the key.
void checkRunoutDimension(const Scene& scene, bool twoD);

struct Runout2DScenario {
  std::shared_ptr<const shallow::Surface> surface;
  shallow::SurfaceFrame frame;
  RunoutPhysics physics;
  shallow::Grid2D grid;
  shallow::ActiveSetOptions active;
  shallow::RunoutOptions run;
  std::vector<double> releaseDepth;  ///< h normal to the bed per cell, m (row-major, x fastest)
  double releaseVolume = 0.0;        ///< sum h / cos(theta) dA, m^3 (= release.volume_m3)
  double releaseVolumeNormal = 0.0;  ///< sum h dA, m^3
  double releaseMaxDepth = 0.0;
  double snapshotValues = 0.0;
  /// topography.kind = "raster": the DEM, release polygons and path (null for analytic surfaces).
  std::shared_ptr<const Terrain> terrain;
  /// Where a cell lies along the path (m): the fall line xi, or the terrain path's arc length.
  shallow::RunoutPath path() const;
};

Runout2DScenario buildRunout2DScenario(const Scene& scene);

struct Runout2DResult {
  shallow::RunoutRecord2D record;
  shallow::RunoutSummary2D summary;
  std::vector<double> finalDepth;
  double wallSeconds = 0.0;
};

Runout2DResult runScenario2D(const Runout2DScenario& scenario, bool showProgress);
std::string honestStops2D(const Runout2DResult& result);
class Hdf5Writer;
/// The 2-D grid in an HDF5 file: /mesh/x (nx), /mesh/y (ny) cell centres, and (ny, nx) /mesh/z,
/// /mesh/cos_theta, /mesh/inside (1 in the domain, 0 outside: a DEM's nodata).
void writeMesh2D(Hdf5Writer& h5, const shallow::Grid2D& grid, const shallow::Surface& surface);
/// A terrain run's extras in runout.h5: /terrain (CRS, geotransform, inside mask, release outline,
/// path vertices), /peak/pressure, /peak/arrival_time.
void writeTerrainData(Hdf5Writer& h5, const Runout2DScenario& scenario, const Runout2DResult& result);
/// A terrain run's hazard maps in the DEM's georeference (GeoTIFF and .asc + .prj): peak_depth,
/// peak_speed, peak_pressure, arrival_time, deposit_depth; and path_profile.csv.
void writeTerrainMaps(OutputStage& stage, const Runout2DScenario& scenario, const Runout2DResult& result,
                      const RunRecord& record);
void writeRunout2D(OutputStage& stage, const Runout2DScenario& scenario, const Runout2DResult& result,
                   const RunRecord& record);

}  // namespace granflow::app
