#pragma once
// A uniform horizontal raster for the 2-D solver, cut into square tiles of T x T cells. The
// state vector holds only the active tiles (those with material and the neighbours it comes
// near), so a release on a large grid pays for the cells it reaches, not for the grid.
#include <cstdint>

namespace granflow::shallow {

struct Grid2D {
  double x0 = 0.0, y0 = 0.0;  ///< lower-left corner, m
  double dx = 1.0, dy = 1.0;  ///< cell sizes, m
  int nx = 0, ny = 0;
  double xc(int i) const { return x0 + (i + 0.5) * dx; }
  double yc(int j) const { return y0 + (j + 0.5) * dy; }
  std::int64_t cells() const { return static_cast<std::int64_t>(nx) * ny; }
  std::int64_t index(int i, int j) const { return static_cast<std::int64_t>(j) * nx + i; }  ///< row-major, x fastest
};

/// Where material leaves the domain, in the order the state vector records its outflow: the four
/// edges of the grid, and the cells outside the domain inside it (a DEM's nodata).
enum class OutflowBoundary : int { West = 0, East = 1, South = 2, North = 3, Outside = 4 };
inline constexpr int kBoundaries = 5;
/// "west" (-x), "east" (+x), "south" (-y), "north" (+y), "outside" (cells outside the domain)
const char* boundaryName(OutflowBoundary e);

struct TileLayout {
  int size = 16;  ///< T
  int tilesX = 0, tilesY = 0;
  TileLayout() = default;
  TileLayout(const Grid2D& grid, int tileSize)
      : size(tileSize), tilesX((grid.nx + tileSize - 1) / tileSize), tilesY((grid.ny + tileSize - 1) / tileSize) {}
  int tiles() const { return tilesX * tilesY; }
  int tileOf(int i, int j) const { return (j / size) * tilesX + i / size; }
  int cellsPerTile() const { return size * size; }
  /// Grid indices of a tile's first cell.
  int originX(int tile) const { return (tile % tilesX) * size; }
  int originY(int tile) const { return (tile / tilesX) * size; }
  /// Calls f(neighbour, dx, dy) for the tile itself and its 8 neighbours that lie in the grid.
  template <class F>
  void forEachNeighbour(int tile, F f) const {
    const int tx = tile % tilesX, ty = tile / tilesX;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = tx + dx, y = ty + dy;
        if (x >= 0 && y >= 0 && x < tilesX && y < tilesY) f(y * tilesX + x, dx, dy);
      }
  }
};

}  // namespace granflow::shallow
