#pragma once
// The semi-discrete 2-D shallow granular equations on a horizontal raster, in the variables
// of Bouchut & Westdickenberg (2004) as SHALTOP uses them (docs/shallow-2d.md): thickness h
// normal to the bed, velocity tangent to it, stored through its horizontal projection u. With
// the bed z = b(x, y), c = cos(theta) = (1 + |grad b|^2)^-1/2, G^-1 = I - c^2 grad b grad b^T,
// H = h / c the volume per horizontal area and M = H u:
//   dH/dt + div(H u) = 0
//   dM/dt + div(alpha M u) + (g'/c) G^-1 grad(h^2/2) = -H c^2 (g + u^T Hess(b) u) grad b - friction
// with g' = K g c. The u^T Hess(b) u term keeps the velocity on a curved bed; it is geometry,
// always on. On a plane the equations are the 1-D ones of ShallowModel in x = s cos(theta),
// term by term (H u_x = h u_s), and the scheme below is the 1-D scheme, operation for
// operation, up to rounding.
//
// Scheme: MUSCL reconstruction of h and u per direction, the 1-D Riemann solvers along face
// normals in (H, H u_n) with g_eff = g' c G^-1_nn, the velocity along the face a passive
// scalar (FaceFlux::transverse); each cell keeps its own pressure coefficient as in 1-D, and
// the off-diagonal pressure (G^-1_xy, fall line off the grid axes) is a cell term from the
// limited slopes. Friction opposes the velocity vector by the 1-D projection on the
// momentum's magnitude |M|_G = sqrt(M^T G M):
//   M = M* max(0, 1 - dt mu_b R H / |M*|_G),   R = c max(0, g + [curvature] u^T Hess(b) u),
// so a cell at rest stays at rest while the magnitude of its driving impulse is within the
// static friction. Friction-held faces carry the 1-D rest states over: a face between two
// cells at rest is held when, on both sides, the tangent driving force of gravity and of the
// surface gradient (the face's difference normal to it, the side's limited slope along it)
// has magnitude <= mu_static R; it then carries no mass and each side's own pressure.
//
// State vector: per active tile (in increasing tile order) T^2 values of H, then of M_x, then
// of M_y, then 5 outflow volumes (OutflowBoundary order). Boundaries: outflow on every edge of
// the grid, and on the cells outside the domain (Surface::inside false, a DEM's nodata): such a
// cell stays empty, a dry neighbour to the flow, and the volume that the faces carry into it
// is the Outside outflow.
#include <cmath>
#include <functional>
#include <memory>
#include <vector>

#include "granflow/flowrule/FrictionLaw.hpp"
#include "granflow/shallow/Grid2D.hpp"
#include "granflow/shallow/ShallowModel.hpp"
#include "granflow/shallow/Surface.hpp"

namespace granflow::shallow {

struct ActiveSetOptions {
  bool enabled = true;  ///< false: every tile is active (same results, bitwise; for tests)
  int tileSize = 16;    ///< T >= 8 (a step moves material at most one cell per stage)
};

/// Geometry of one cell, from the surface at its centre.
struct CellGeometry {
  double c = 1.0;                          ///< cos(theta)
  double bx = 0.0, by = 0.0;               ///< grad b
  double bxx = 0.0, bxy = 0.0, byy = 0.0;  ///< Hess b
  double axx = 0.0, axy = 0.0, ayy = 0.0;  ///< (g'/c) G^-1
  bool outside = false;                    ///< outside the domain: stays empty, its inflow leaves the run
  double gEffX() const { return axx * c * c; }
  double gEffY() const { return ayy * c * c; }
  /// u^T Hess(b) u for a horizontal velocity u (1/m times m^2/s^2).
  double curvature(double ux, double uy) const { return ux * ux * bxx + 2.0 * ux * uy * bxy + uy * uy * byy; }
  /// Length along the bed of a tangent vector given by its horizontal projection (x, y):
  /// sqrt(x^T G x) = sqrt(x^2 + y^2 + (grad b . (x, y))^2).
  double bedLength(double x, double y) const {
    const double z = bx * x + by * y;
    return std::sqrt(x * x + y * y + z * z);
  }
};

/// A cell's state for diagnostics: H (m), M (m^2/s), h = c H, horizontal velocity u (m/s) and
/// the speed along the bed |V| (m/s).
struct CellState {
  int i = 0, j = 0;
  double H = 0.0, Mx = 0.0, My = 0.0;
  double h = 0.0, ux = 0.0, uy = 0.0, speed = 0.0;
  const CellGeometry* geometry = nullptr;
};

class ShallowModel2D {
 public:
  ShallowModel2D(const Grid2D& grid, const Surface& surface, const flowrule::FrictionLaw& friction,
                 const ModelParameters& parameters, const SpatialScheme& scheme, const ActiveSetOptions& active = {});
  ~ShallowModel2D();
  ShallowModel2D(const ShallowModel2D&) = delete;
  ShallowModel2D& operator=(const ShallowModel2D&) = delete;

  const Grid2D& grid() const { return grid_; }
  const TileLayout& layout() const { return layout_; }
  const ModelParameters& parameters() const { return params_; }
  const flowrule::FrictionLaw& friction() const { return friction_; }
  const Surface& surface() const { return surface_; }
  /// The length of a state vector in the current layout.
  int size() const;
  int activeTileCount() const { return static_cast<int>(active_.size()); }
  const std::vector<int>& activeTiles() const { return active_; }
  /// Offset of the outflow volumes (kBoundaries, OutflowBoundary order) in the state vector.
  int outflowOffset() const { return size() - kBoundaries; }

  /// Sets the layout for an initial field of normal thickness h (nx * ny, row-major, m) at
  /// rest and returns the state vector (H = h / c, M = 0, no outflow).
  std::vector<double> initialState(const std::vector<double>& thickness);
  /// Same, from thickness and horizontal velocity fields (m, m/s); empty velocity: at rest.
  std::vector<double> initialState(const std::vector<double>& thickness, const std::vector<double>& ux,
                                   const std::vector<double>& uy);
  /// Calls f for every cell of the active tiles that lies in the grid (dry cells included).
  void forEachCell(const double* U, const std::function<void(const CellState&)>& f) const;
  /// Full-grid fields of h (m) and horizontal velocity (m/s); cells outside the active set are 0.
  void fields(const double* U, std::vector<double>& h, std::vector<double>& ux, std::vector<double>& uy) const;
  const CellGeometry& geometry(int i, int j) const;

  /// Classifies cells at rest and friction-held faces for the next step.
  void prepare(double t, const double* U);
  /// The frictionless operator dU/dt.
  void rhs(double t, const double* U, double* dUdt);
  void applyFriction(double t, double dt, double* U);
  void applyFrictionImpulse(double dt, double* U) const;
  /// The CFL step: dt (r + A dt) <= cfl with r = max over wet cells of s_x/dx + s_y/dy (wave
  /// speeds, 2c at a front) and A the matching bound on acceleration within the step (1-D's
  /// rule with the two directions added, as the unsplit update needs). Infinity if all is dry.
  double stableStep(const double* U, double cfl) const;
  /// After a step: the tiles the next step needs (tiles holding material and the neighbours
  /// it comes within 4 cells of). If that set differs from the layout (it grows, or shrinks by a quarter),
  /// the layout changes, `next` receives the state in it and true is returned.
  bool updateActiveSet(const double* U, std::vector<double>& next);
  int heldFaces() const;
  /// Every face of the active tiles held by friction (so every cell at rest): nothing moves again.
  bool staticEquilibrium() const;
  double velocityOf(double h, double M, double c) const;

 private:
  struct Patch;
  struct TileGeometry;
  void ensureGeometry(int tile);
  void setLayout(std::vector<int> tiles);
  void gatherPatch(int slot, const double* U, Patch& p) const;
  std::vector<int> neededTiles(const double* U) const;
  int slotOf(int tile) const { return slot_[static_cast<std::size_t>(tile)]; }

  Grid2D grid_;
  TileLayout layout_;
  const Surface& surface_;
  const flowrule::FrictionLaw& friction_;
  ModelParameters params_;
  SpatialScheme scheme_;
  ActiveSetOptions activeOptions_;
  bool classify_ = true;

  std::vector<int> active_;  // tile ids, increasing
  std::vector<int> slot_;    // tile id -> slot or -1
  std::vector<std::unique_ptr<TileGeometry>> geometry_;  // per tile id, computed on demand
  // Per slot, T^2 cells: rest flag, velocity and momentum at the start of the step.
  std::vector<char> rest_;
  std::vector<double> uStartX_, uStartY_, mStartX_, mStartY_;
  // Per slot, (T + 1) T faces normal to x and to y.
  std::vector<char> heldX_, heldY_;
};

}  // namespace granflow::shallow
