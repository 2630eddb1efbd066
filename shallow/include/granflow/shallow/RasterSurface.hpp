#pragma once
// A bed sampled on a raster: elevations at cell centres (a DEM), NaN where the DEM has no data.
// The 2-D model reads b and its derivatives at the centres of its own cells, which are the
// raster's, so values there are the samples and their finite differences:
//   grad b: central differences where both neighbours have data, one-sided where one has;
//   Hess b: central differences of that gradient where both neighbours have data, 0 elsewhere.
// Between centres the fields are interpolated bilinearly. Cells without data are outside the
// domain (Surface::inside); their elevation is filled from the nearest cells with data (breadth
// first, the mean of the neighbours already filled), so a face next to them sees a continued bed.
#include <cstdint>
#include <string>
#include <vector>

#include "granflow/shallow/Grid2D.hpp"
#include "granflow/shallow/Surface.hpp"

namespace granflow::shallow {

class RasterSurface final : public Surface {
 public:
  /// `elevation`: grid.nx * grid.ny values, row-major from the south-west cell (x fastest), m;
  /// NaN marks no data. At least one value must be finite.
  RasterSurface(const Grid2D& grid, std::vector<double> elevation, std::string description);
  SurfacePoint at(double x, double y) const override;
  bool inside(double x, double y) const override;
  std::string describe() const override { return description_; }
  const Grid2D& grid() const { return grid_; }
  /// Cells with data.
  std::int64_t insideCells() const { return insideCount_; }
  /// The elevation at a cell centre (filled where it has no data).
  double elevation(int i, int j) const { return point_[static_cast<std::size_t>(grid_.index(i, j))].b; }
  bool hasData(int i, int j) const { return inside_[static_cast<std::size_t>(grid_.index(i, j))] != 0; }

 private:
  Grid2D grid_;
  std::vector<SurfacePoint> point_;
  std::vector<char> inside_;
  std::int64_t insideCount_ = 0;
  std::string description_;
};

}  // namespace granflow::shallow
