#include "granflow/shallow/RasterSurface.hpp"

#include <algorithm>
#include <cmath>
#include <deque>

#include "granflow/shallow/ShallowError.hpp"

namespace granflow::shallow {

RasterSurface::RasterSurface(const Grid2D& grid, std::vector<double> z, std::string description)
    : grid_(grid), description_(std::move(description)) {
  const std::size_t n = static_cast<std::size_t>(grid.cells());
  if (grid.nx < 3 || grid.ny < 3) throw ShallowError("raster surface: needs at least 3 x 3 cells");
  if (z.size() != n) throw ShallowError("raster surface: elevation has the wrong size");
  inside_.assign(n, 0);
  std::deque<std::size_t> queue;
  for (std::size_t k = 0; k < n; ++k)
    if (std::isfinite(z[k])) {
      inside_[k] = 1;
      ++insideCount_;
      queue.push_back(k);
    }
  if (insideCount_ == 0) throw ShallowError("raster surface: no cell has data");
  // Fill cells without data breadth first from those with data: each takes the mean of its
  // neighbours filled before it.
  std::vector<char> known(inside_);
  const int nx = grid.nx, ny = grid.ny;
  while (!queue.empty()) {
    const std::size_t k = queue.front();
    queue.pop_front();
    const int i = static_cast<int>(k % static_cast<std::size_t>(nx)), j = static_cast<int>(k / static_cast<std::size_t>(nx));
    const int di[4] = {-1, 1, 0, 0}, dj[4] = {0, 0, -1, 1};
    for (int q = 0; q < 4; ++q) {
      const int a = i + di[q], b = j + dj[q];
      if (a < 0 || b < 0 || a >= nx || b >= ny) continue;
      const std::size_t m = static_cast<std::size_t>(grid.index(a, b));
      if (known[m]) continue;
      double sum = 0.0;
      int count = 0;
      for (int r = 0; r < 4; ++r) {
        const int c = a + di[r], d = b + dj[r];
        if (c < 0 || d < 0 || c >= nx || d >= ny) continue;
        const std::size_t o = static_cast<std::size_t>(grid.index(c, d));
        if (known[o]) {
          sum += z[o];
          ++count;
        }
      }
      z[m] = sum / count;
      known[m] = 1;
      queue.push_back(m);
    }
  }
  point_.resize(n);
  const double dx = grid.dx, dy = grid.dy;
  // Whether a neighbour exists and has data (for a cell without data, whether it exists: its
  // derivatives come from the filled field).
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::size_t k = static_cast<std::size_t>(grid.index(i, j));
      const bool self = inside_[k] != 0;
      auto usable = [&](int a, int b) {
        if (a < 0 || b < 0 || a >= nx || b >= ny) return false;
        return !self || inside_[static_cast<std::size_t>(grid.index(a, b))] != 0;
      };
      auto zz = [&](int a, int b) { return z[static_cast<std::size_t>(grid.index(a, b))]; };
      SurfacePoint& p = point_[k];
      p.b = z[k];
      const bool w = usable(i - 1, j), e = usable(i + 1, j), s = usable(i, j - 1), nn = usable(i, j + 1);
      if (w && e) {
        p.bx = (zz(i + 1, j) - zz(i - 1, j)) / (2.0 * dx);
      } else if (e) {
        p.bx = (zz(i + 1, j) - z[k]) / dx;
      } else if (w) {
        p.bx = (z[k] - zz(i - 1, j)) / dx;
      }
      if (s && nn) {
        p.by = (zz(i, j + 1) - zz(i, j - 1)) / (2.0 * dy);
      } else if (nn) {
        p.by = (zz(i, j + 1) - z[k]) / dy;
      } else if (s) {
        p.by = (z[k] - zz(i, j - 1)) / dy;
      }
    }
  // The Hessian as the central difference of the gradient field (not the compact second
  // difference): the model's metric G = I + grad b grad b^T changes from cell to cell with this
  // gradient, and the curvature term u^T Hess(b) u keeps the kinetic energy only if it sees the
  // same bed. The compact stencil responds most to the 2-dx mode of a DEM's noise, which the
  // central gradient does not see at all; at 100 m/s that mismatch feeds energy into the flow.
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::size_t k = static_cast<std::size_t>(grid.index(i, j));
      if (!inside_[k]) continue;  // outside cells keep no curvature: nothing flows there
      auto usable = [&](int a, int b) {
        return a >= 0 && b >= 0 && a < nx && b < ny && inside_[static_cast<std::size_t>(grid.index(a, b))] != 0;
      };
      auto at = [&](int a, int b) -> const SurfacePoint& { return point_[static_cast<std::size_t>(grid.index(a, b))]; };
      SurfacePoint& p = point_[k];
      if (usable(i - 1, j) && usable(i + 1, j)) {
        p.bxx = (at(i + 1, j).bx - at(i - 1, j).bx) / (2.0 * dx);
        p.bxy = 0.5 * (at(i + 1, j).by - at(i - 1, j).by) / (2.0 * dx);
      }
      if (usable(i, j - 1) && usable(i, j + 1)) {
        p.byy = (at(i, j + 1).by - at(i, j - 1).by) / (2.0 * dy);
        p.bxy += 0.5 * (at(i, j + 1).bx - at(i, j - 1).bx) / (2.0 * dy);
      }
      if (!(usable(i - 1, j) && usable(i + 1, j) && usable(i, j - 1) && usable(i, j + 1))) p.bxy = 0.0;
    }
}

SurfacePoint RasterSurface::at(double x, double y) const {
  // Bilinear between the four nearest centres (clamped at the raster's edge).
  const double fx = std::clamp((x - grid_.x0) / grid_.dx - 0.5, 0.0, static_cast<double>(grid_.nx - 1));
  const double fy = std::clamp((y - grid_.y0) / grid_.dy - 0.5, 0.0, static_cast<double>(grid_.ny - 1));
  const int i = std::min(static_cast<int>(fx), grid_.nx - 2), j = std::min(static_cast<int>(fy), grid_.ny - 2);
  const double a = fx - i, b = fy - j;
  const SurfacePoint& p00 = point_[static_cast<std::size_t>(grid_.index(i, j))];
  const SurfacePoint& p10 = point_[static_cast<std::size_t>(grid_.index(i + 1, j))];
  const SurfacePoint& p01 = point_[static_cast<std::size_t>(grid_.index(i, j + 1))];
  const SurfacePoint& p11 = point_[static_cast<std::size_t>(grid_.index(i + 1, j + 1))];
  const double w00 = (1 - a) * (1 - b), w10 = a * (1 - b), w01 = (1 - a) * b, w11 = a * b;
  auto mix = [&](double SurfacePoint::*f) { return w00 * p00.*f + w10 * p10.*f + w01 * p01.*f + w11 * p11.*f; };
  SurfacePoint s;
  s.b = mix(&SurfacePoint::b);
  s.bx = mix(&SurfacePoint::bx);
  s.by = mix(&SurfacePoint::by);
  s.bxx = mix(&SurfacePoint::bxx);
  s.bxy = mix(&SurfacePoint::bxy);
  s.byy = mix(&SurfacePoint::byy);
  return s;
}

bool RasterSurface::inside(double x, double y) const {
  const double fx = (x - grid_.x0) / grid_.dx, fy = (y - grid_.y0) / grid_.dy;
  if (!(fx >= 0.0 && fy >= 0.0 && fx < grid_.nx && fy < grid_.ny)) return false;
  return inside_[static_cast<std::size_t>(grid_.index(static_cast<int>(fx), static_cast<int>(fy)))] != 0;
}

}  // namespace granflow::shallow
