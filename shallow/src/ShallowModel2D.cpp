#include "granflow/shallow/ShallowModel2D.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "granflow/shallow/ShallowError.hpp"

namespace granflow::shallow {

const char* boundaryName(OutflowBoundary e) {
  switch (e) {
    case OutflowBoundary::West: return "west";
    case OutflowBoundary::East: return "east";
    case OutflowBoundary::South: return "south";
    case OutflowBoundary::North: return "north";
    case OutflowBoundary::Outside: return "outside";
  }
  return "?";
}

struct ShallowModel2D::TileGeometry {
  std::vector<CellGeometry> cell;  // T^2, row-major
};

// A tile with two rings of neighbouring cells (the MUSCL stencil), (T + 4)^2, row-major.
struct ShallowModel2D::Patch {
  int w = 0;
  std::vector<double> H, Mx, My, h, ux, uy;
  std::vector<double> shx, shy, suxx, suxy, suyx, suyy;  // limited slopes (per cell)
  std::vector<char> rest;
  std::vector<const CellGeometry*> geo;
  bool wet = false;
  int aLo = 0, aHi = -1, bLo = 0, bHi = -1;  // bounding box of the patch cells with material
  // Face fluxes of the tile: (T + 1) T normal to x, T (T + 1) normal to y.
  std::vector<double> mX, lX, rX, tX, mY, lY, rY, tY;
  explicit Patch(int T) : w(T + 4) {
    const std::size_t n = static_cast<std::size_t>(w * w), f = static_cast<std::size_t>((T + 1) * T);
    for (auto* v : {&H, &Mx, &My, &h, &ux, &uy, &shx, &shy, &suxx, &suxy, &suyx, &suyy}) v->assign(n, 0.0);
    rest.assign(n, 0);
    geo.assign(n, nullptr);
    for (auto* v : {&mX, &lX, &rX, &tX, &mY, &lY, &rY, &tY}) v->assign(f, 0.0);
  }
  std::size_t at(int a, int b) const { return static_cast<std::size_t>(b * w + a); }
};

ShallowModel2D::ShallowModel2D(const Grid2D& grid, const Surface& surface, const flowrule::FrictionLaw& friction,
                               const ModelParameters& p, const SpatialScheme& scheme, const ActiveSetOptions& active)
    : grid_(grid), surface_(surface), friction_(friction), params_(p), scheme_(scheme), activeOptions_(active) {
  if (grid.nx < 4 || grid.ny < 4) throw ShallowError("grid: needs at least 4 x 4 cells");
  if (!(grid.dx > 0.0) || !(grid.dy > 0.0)) throw ShallowError("grid: cell sizes must be > 0");
  if (active.tileSize < 8) throw ShallowError("grid: tile size must be >= 8");
  if (!(p.K > 0.0) || !(p.alpha >= 1.0) || !(p.gravity > 0.0) || !(p.particleDiameter > 0.0))
    throw ShallowError("model: needs K > 0, alpha >= 1, g > 0, d > 0");
  layout_ = TileLayout(grid, active.tileSize);
  slot_.assign(static_cast<std::size_t>(layout_.tiles()), -1);
  geometry_.resize(static_cast<std::size_t>(layout_.tiles()));
}

ShallowModel2D::~ShallowModel2D() = default;

int ShallowModel2D::size() const {
  return static_cast<int>(active_.size()) * 3 * layout_.cellsPerTile() + kBoundaries;
}

double ShallowModel2D::velocityOf(double h, double M, double c) const {
  if (h <= 0.0) return 0.0;
  const double eps = params_.velocityEpsilon;
  return 2.0 * c * h * M / (h * h + std::max(h * h, eps * eps));
}

void ShallowModel2D::ensureGeometry(int tile) {
  auto& g = geometry_[static_cast<std::size_t>(tile)];
  if (g) return;
  g = std::make_unique<TileGeometry>();
  const int T = layout_.size;
  g->cell.resize(static_cast<std::size_t>(T * T));
  const int i0 = layout_.originX(tile), j0 = layout_.originY(tile);
  const double kg = params_.K * params_.gravity;
  for (int b = 0; b < T; ++b)
    for (int a = 0; a < T; ++a) {
      // Cells past the grid's edge (partial tiles) take the edge cell's geometry.
      const int i = std::min(i0 + a, grid_.nx - 1), j = std::min(j0 + b, grid_.ny - 1);
      const SurfacePoint s = surface_.at(grid_.xc(i), grid_.yc(j));
      CellGeometry& cg = g->cell[static_cast<std::size_t>(b * T + a)];
      cg.outside = !surface_.inside(grid_.xc(i), grid_.yc(j));
      cg.bx = s.bx;
      cg.by = s.by;
      cg.bxx = s.bxx;
      cg.bxy = s.bxy;
      cg.byy = s.byy;
      cg.c = 1.0 / s.secTheta();
      const double c2 = cg.c * cg.c;
      // (g'/c) G^-1 with g' = K g c: K g (I - c^2 grad b grad b^T).
      cg.axx = kg * (1.0 - c2 * s.bx * s.bx);
      cg.axy = -kg * c2 * s.bx * s.by;
      cg.ayy = kg * (1.0 - c2 * s.by * s.by);
    }
}

const CellGeometry& ShallowModel2D::geometry(int i, int j) const {
  const int t = layout_.tileOf(i, j);
  const auto& g = geometry_[static_cast<std::size_t>(t)];
  if (!g) throw ShallowError("grid: geometry asked for a cell outside the active tiles");
  const int T = layout_.size;
  return g->cell[static_cast<std::size_t>((j % T) * T + i % T)];
}

void ShallowModel2D::setLayout(std::vector<int> tiles) {
  std::sort(tiles.begin(), tiles.end());
  for (int t : active_) slot_[static_cast<std::size_t>(t)] = -1;
  active_ = std::move(tiles);
  for (std::size_t s = 0; s < active_.size(); ++s) slot_[static_cast<std::size_t>(active_[s])] = static_cast<int>(s);
  // Geometry for the active tiles and their neighbours (the patches read one ring of them).
  for (int t : active_) layout_.forEachNeighbour(t, [&](int n, int, int) { ensureGeometry(n); });
  const std::size_t cells = active_.size() * static_cast<std::size_t>(layout_.cellsPerTile());
  const std::size_t faces = active_.size() * static_cast<std::size_t>((layout_.size + 1) * layout_.size);
  rest_.assign(cells, 1);
  for (auto* v : {&uStartX_, &uStartY_, &mStartX_, &mStartY_}) v->assign(cells, 0.0);
  heldX_.assign(faces, 0);
  heldY_.assign(faces, 0);
}

std::vector<double> ShallowModel2D::initialState(const std::vector<double>& thickness) {
  return initialState(thickness, {}, {});
}

std::vector<double> ShallowModel2D::initialState(const std::vector<double>& thickness, const std::vector<double>& ux,
                                                 const std::vector<double>& uy) {
  const std::size_t n = static_cast<std::size_t>(grid_.cells());
  if (thickness.size() != n) throw ShallowError("initial state: the thickness field has the wrong size");
  if (!ux.empty() && (ux.size() != n || uy.size() != n))
    throw ShallowError("initial state: the velocity fields have the wrong size");
  const int T = layout_.size;
  // One pass over the field, cheap where it is zero (most of a large grid).
  std::vector<char> wet(static_cast<std::size_t>(layout_.tiles()), 0);
  for (int j = 0; j < grid_.ny; ++j) {
    const double* row = thickness.data() + grid_.index(0, j);
    const int rowTiles = (j / T) * layout_.tilesX;
    for (int i = 0; i < grid_.nx; ++i) {
      const double h = row[i];
      if (h == 0.0) continue;
      if (!(h > 0.0) || !std::isfinite(h)) throw ShallowError("initial state: thickness must be finite and >= 0");
      wet[static_cast<std::size_t>(rowTiles + i / T)] = 1;
    }
  }
  std::vector<int> tiles;
  for (int t = 0; t < layout_.tiles(); ++t) {
    bool need = !activeOptions_.enabled;
    layout_.forEachNeighbour(t, [&](int nb, int, int) { need = need || wet[static_cast<std::size_t>(nb)]; });
    if (need) tiles.push_back(t);
  }
  setLayout(std::move(tiles));
  std::vector<double> U(static_cast<std::size_t>(size()), 0.0);
  const std::size_t cpt = static_cast<std::size_t>(layout_.cellsPerTile());
  for (std::size_t s = 0; s < active_.size(); ++s) {
    const int t = active_[s];
    const int i0 = layout_.originX(t), j0 = layout_.originY(t);
    for (int b = 0; b < T; ++b)
      for (int a = 0; a < T; ++a) {
        const int i = i0 + a, j = j0 + b;
        if (i >= grid_.nx || j >= grid_.ny) continue;
        const std::size_t k = static_cast<std::size_t>(grid_.index(i, j)), l = static_cast<std::size_t>(b * T + a);
        const CellGeometry& cg = geometry(i, j);
        if (cg.outside && thickness[k] > 0.0)
          throw ShallowError("initial state: material in a cell outside the domain (i = " + std::to_string(i) +
                             ", j = " + std::to_string(j) + ")");
        const double H = thickness[k] / cg.c;
        U[3 * s * cpt + l] = H;
        if (!ux.empty()) {
          U[(3 * s + 1) * cpt + l] = H * ux[k];
          U[(3 * s + 2) * cpt + l] = H * uy[k];
        }
      }
  }
  return U;
}

void ShallowModel2D::gatherPatch(int slot, const double* U, Patch& p) const {
  const int T = layout_.size;
  const int tile = active_[static_cast<std::size_t>(slot)];
  const int i0 = layout_.originX(tile) - 2, j0 = layout_.originY(tile) - 2;
  const std::size_t cpt = static_cast<std::size_t>(layout_.cellsPerTile());
  p.wet = false;
  p.aLo = p.bLo = p.w;
  p.aHi = p.bHi = -1;
  // Row by row: a patch row spans at most three tiles (two cells of the left neighbour, the
  // tile, two of the right one), so the tile and slot lookups are made per segment, not per cell.
  for (int b = 0; b < p.w; ++b) {
    const int j = j0 + b, jc = std::clamp(j, 0, grid_.ny - 1);
    const int tileRow = (jc / T) * layout_.tilesX;
    const std::size_t rowInTile = static_cast<std::size_t>((jc % T) * T);
    int segTile = -1, segSlot = -1;
    const CellGeometry* segGeo = nullptr;
    std::size_t base = 0;
    for (int a = 0; a < p.w; ++a) {
      const int i = i0 + a, ic = std::clamp(i, 0, grid_.nx - 1);
      const int t = tileRow + ic / T;
      if (t != segTile) {
        segTile = t;
        segSlot = slotOf(t);
        segGeo = geometry_[static_cast<std::size_t>(t)]->cell.data();
        base = 3 * static_cast<std::size_t>(std::max(segSlot, 0)) * cpt;
      }
      const std::size_t l = rowInTile + static_cast<std::size_t>(ic % T);
      const std::size_t e = p.at(a, b);
      double H = 0.0, Mx = 0.0, My = 0.0;
      if (segSlot >= 0) {
        H = U[base + l];
        Mx = U[base + cpt + l];
        My = U[base + 2 * cpt + l];
      }
      // Outflow ghosts: zero gradient, never inflow (as the 1-D Outflow boundary).
      if (i < 0) Mx = std::min(Mx, 0.0);
      if (i >= grid_.nx) Mx = std::max(Mx, 0.0);
      if (j < 0) My = std::min(My, 0.0);
      if (j >= grid_.ny) My = std::max(My, 0.0);
      const CellGeometry* g = segGeo + l;
      p.geo[e] = g;
      p.H[e] = H;
      p.Mx[e] = Mx;
      p.My[e] = My;
      p.rest[e] = classify_ && Mx == 0.0 && My == 0.0 ? 1 : 0;
      if (H == 0.0) {
        p.h[e] = p.ux[e] = p.uy[e] = 0.0;
        continue;
      }
      const double h = g->c * H;
      p.h[e] = h;
      p.ux[e] = velocityOf(h, Mx, g->c);
      p.uy[e] = velocityOf(h, My, g->c);
      p.wet = true;  // a round-off negative depth counts as material
      p.aLo = std::min(p.aLo, a);
      p.aHi = std::max(p.aHi, a);
      p.bLo = std::min(p.bLo, b);
      p.bHi = std::max(p.bHi, b);
    }
  }
  // Slopes where a face can carry a flux: two cells around the material (a dry cell between dry
  // or wet neighbours has zero slope of h, so faces farther out carry nothing). A tile at the
  // edge of the flow pays for the cells the flow reaches, not for the whole tile.
  for (auto* v : {&p.shx, &p.shy, &p.suxx, &p.suxy, &p.suyx, &p.suyy}) std::fill(v->begin(), v->end(), 0.0);
  if (!p.wet) return;
  const Limiter lim = scheme_.limiter;
  for (int b = std::max(1, p.bLo - 2); b <= std::min(p.w - 2, p.bHi + 2); ++b)
    for (int a = std::max(1, p.aLo - 2); a <= std::min(p.w - 2, p.aHi + 2); ++a) {
      const std::size_t c = p.at(a, b), w = p.at(a - 1, b), e = p.at(a + 1, b), s = p.at(a, b - 1), n = p.at(a, b + 1);
      p.shx[c] = limitedSlope(lim, p.h[c] - p.h[w], p.h[e] - p.h[c]);
      p.shy[c] = limitedSlope(lim, p.h[c] - p.h[s], p.h[n] - p.h[c]);
      p.suxx[c] = limitedSlope(lim, p.ux[c] - p.ux[w], p.ux[e] - p.ux[c]);
      p.suyx[c] = limitedSlope(lim, p.uy[c] - p.uy[w], p.uy[e] - p.uy[c]);
      p.suxy[c] = limitedSlope(lim, p.ux[c] - p.ux[s], p.ux[n] - p.ux[c]);
      p.suyy[c] = limitedSlope(lim, p.uy[c] - p.uy[s], p.uy[n] - p.uy[c]);
    }
}

void ShallowModel2D::prepare(double, const double* U) {
  const int T = layout_.size;
  const int slots = static_cast<int>(active_.size());
  const std::size_t cpt = static_cast<std::size_t>(layout_.cellsPerTile());
  const std::size_t fpt = static_cast<std::size_t>((T + 1) * T);
  const double g = params_.gravity, d = params_.particleDiameter, K = params_.K;
  // Is the face between patch cells l and r (neighbours along x or along y) held by friction
  // on both sides?
  auto heldFace = [&](const Patch& p, std::size_t l, std::size_t r, bool alongX) -> char {
    if (!p.rest[l] || !p.rest[r]) return 0;
    const double hl = p.h[l], hr = p.h[r];
    if (hl <= 0.0 && hr <= 0.0) return 1;
    double muStatic = 1e300;
    if (hl > 0.0) muStatic = std::min(muStatic, friction_.muStatic(hl / d));
    if (hr > 0.0) muStatic = std::min(muStatic, friction_.muStatic(hr / d));
    const double normal = (hr - hl) / (alongX ? grid_.dx : grid_.dy);
    for (std::size_t k : {l, r}) {
      const CellGeometry& cg = *p.geo[k];
      const double gx = alongX ? normal : p.shx[k] / grid_.dx;
      const double gy = alongX ? p.shy[k] / grid_.dy : normal;
      // Driving force per unit mass, tangent to the bed: -G^-1 w with w = g grad b + g' grad h;
      // its magnitude squared is w^T G^-1 w.
      const double gp = K * g * cg.c;
      const double wx = g * cg.bx + gp * gx, wy = g * cg.by + gp * gy;
      const double wb = cg.bx * wx + cg.by * wy;
      const double f2 = wx * wx + wy * wy - cg.c * cg.c * wb * wb;
      const double limit = muStatic * g * cg.c;
      if (!(f2 <= limit * limit)) return 0;
    }
    return 1;
  };
#pragma omp parallel
  {
    Patch p(T);
#pragma omp for schedule(static)
    for (int s = 0; s < slots; ++s) {
      const std::size_t cb = static_cast<std::size_t>(s) * cpt, fb = static_cast<std::size_t>(s) * fpt;
      gatherPatch(s, U, p);
      for (int b = 0; b < T; ++b)
        for (int a = 0; a < T; ++a) {
          const std::size_t e = p.at(a + 2, b + 2), l = cb + static_cast<std::size_t>(b * T + a);
          rest_[l] = p.rest[e];
          uStartX_[l] = p.ux[e];
          uStartY_[l] = p.uy[e];
          mStartX_[l] = p.Mx[e];
          mStartY_[l] = p.My[e];
        }
      for (int b = 0; b < T; ++b)
        for (int f = 0; f <= T; ++f) {
          heldX_[fb + static_cast<std::size_t>(b * (T + 1) + f)] =
              classify_ ? heldFace(p, p.at(f + 1, b + 2), p.at(f + 2, b + 2), true) : 0;
          heldY_[fb + static_cast<std::size_t>(f * T + b)] =
              classify_ ? heldFace(p, p.at(b + 2, f + 1), p.at(b + 2, f + 2), false) : 0;
        }
    }
  }
}

int ShallowModel2D::heldFaces() const {
  return static_cast<int>(std::count(heldX_.begin(), heldX_.end(), 1) + std::count(heldY_.begin(), heldY_.end(), 1));
}

bool ShallowModel2D::staticEquilibrium() const {
  return classify_ && std::all_of(heldX_.begin(), heldX_.end(), [](char h) { return h == 1; }) &&
         std::all_of(heldY_.begin(), heldY_.end(), [](char h) { return h == 1; });
}

void ShallowModel2D::rhs(double, const double* U, double* dUdt) {
  const int T = layout_.size;
  const int slots = static_cast<int>(active_.size());
  const std::size_t cpt = static_cast<std::size_t>(layout_.cellsPerTile());
  const std::size_t fpt = static_cast<std::size_t>((T + 1) * T);
  const double g = params_.gravity, alpha = params_.alpha;
  const double invX = 1.0 / grid_.dx, invY = 1.0 / grid_.dy;
  std::vector<double> outflow(static_cast<std::size_t>(slots) * kBoundaries, 0.0);
#pragma omp parallel
  {
    Patch p(T);
    // One face: left/lower state from cell l's + side, right/upper from cell r's - side.
    auto face = [&](std::size_t l, std::size_t r, bool alongX, char held, double& mass, double& momL, double& momR,
                    double& trans) {
      const CellGeometry &gl = *p.geo[l], &gr = *p.geo[r];
      const double hl = p.h[l] + 0.5 * (alongX ? p.shx[l] : p.shy[l]);
      const double hr = p.h[r] - 0.5 * (alongX ? p.shx[r] : p.shy[r]);
      const double el = alongX ? gl.gEffX() : gl.gEffY(), er = alongX ? gr.gEffX() : gr.gEffY();
      FaceState L, R;
      L.h = hl / gl.c;
      R.h = hr / gr.c;
      if (held) {
        mass = 0.0;
        momL = 0.5 * el * L.h * L.h;
        momR = 0.5 * er * R.h * R.h;
        trans = 0.0;
        return;
      }
      // No velocity where there is no material.
      if (hl > 0.0) {
        L.u = alongX ? p.ux[l] + 0.5 * p.suxx[l] : p.uy[l] + 0.5 * p.suyy[l];
        L.v = alongX ? p.uy[l] + 0.5 * p.suyx[l] : p.ux[l] + 0.5 * p.suxy[l];
      }
      if (hr > 0.0) {
        R.u = alongX ? p.ux[r] - 0.5 * p.suxx[r] : p.uy[r] - 0.5 * p.suyy[r];
        R.v = alongX ? p.uy[r] - 0.5 * p.suyx[r] : p.ux[r] - 0.5 * p.suxy[r];
      }
      const FluxParameters fp{0.5 * (el + er), alpha};
      const FaceFlux F = scheme_.flux(L, R, fp);
      mass = F.mass;
      momL = F.momentum + 0.5 * (el - fp.gPrime) * L.h * L.h;
      momR = F.momentum + 0.5 * (er - fp.gPrime) * R.h * R.h;
      trans = F.transverse;
    };
#pragma omp for schedule(static)
    for (int s = 0; s < slots; ++s) {
      const std::size_t base = 3 * static_cast<std::size_t>(s) * cpt, fb = static_cast<std::size_t>(s) * fpt;
      gatherPatch(s, U, p);
      if (!p.wet) {  // nothing in or next to the tile moves
        std::fill(dUdt + base, dUdt + base + 3 * cpt, 0.0);
        continue;
      }
      // Faces with material on a side (patch cells f + 1, f + 2 along the normal); the others
      // carry nothing.
      for (auto* v : {&p.mX, &p.lX, &p.rX, &p.tX, &p.mY, &p.lY, &p.rY, &p.tY}) std::fill(v->begin(), v->end(), 0.0);
      const int fxLo = std::max(0, p.aLo - 2), fxHi = std::min(T, p.aHi - 1);
      const int fyLo = std::max(0, p.bLo - 2), fyHi = std::min(T, p.bHi - 1);
      for (int b = std::max(0, p.bLo - 2); b <= std::min(T - 1, p.bHi - 2); ++b)
        for (int f = fxLo; f <= fxHi; ++f) {
          const std::size_t kx = static_cast<std::size_t>(b * (T + 1) + f);
          face(p.at(f + 1, b + 2), p.at(f + 2, b + 2), true, heldX_[fb + kx], p.mX[kx], p.lX[kx], p.rX[kx], p.tX[kx]);
        }
      for (int f = fyLo; f <= fyHi; ++f)
        for (int b = std::max(0, p.aLo - 2); b <= std::min(T - 1, p.aHi - 2); ++b) {
          const std::size_t ky = static_cast<std::size_t>(f * T + b);
          face(p.at(b + 2, f + 1), p.at(b + 2, f + 2), false, heldY_[fb + ky], p.mY[ky], p.lY[ky], p.rY[ky], p.tY[ky]);
        }
      const int tile = active_[static_cast<std::size_t>(s)];
      const int i0 = layout_.originX(tile), j0 = layout_.originY(tile);
      // Outflow edges let nothing in: the ghost copies the edge cell with its velocity clipped,
      // but HLL's averaging would still carry ghost mass inwards from an edge the flow moves
      // away from. Such a face becomes a wall: no mass, the inner cell's own pressure (its
      // reconstructed depth at the face, `side` = -1 for its lower face, +1 for its upper one).
      auto wall = [&](double& mass, double& trans, double& innerMomentum, std::size_t cell, bool alongX, double side) {
        const double H = (p.h[cell] + 0.5 * side * (alongX ? p.shx[cell] : p.shy[cell])) / p.geo[cell]->c;
        mass = trans = 0.0;
        innerMomentum = 0.5 * (alongX ? p.geo[cell]->gEffX() : p.geo[cell]->gEffY()) * H * H;
      };
      const int fe = grid_.nx - i0, fn = grid_.ny - j0;  // the east and north edge faces, if in this tile
      for (int b = 0; b < T; ++b) {
        const std::size_t west = static_cast<std::size_t>(b * (T + 1)), south = static_cast<std::size_t>(b);
        if (i0 == 0 && p.mX[west] > 0.0) wall(p.mX[west], p.tX[west], p.rX[west], p.at(2, b + 2), true, -1.0);
        if (j0 == 0 && p.mY[south] > 0.0) wall(p.mY[south], p.tY[south], p.rY[south], p.at(b + 2, 2), false, -1.0);
        if (fe >= 1 && fe <= T) {
          const std::size_t east = static_cast<std::size_t>(b * (T + 1) + fe);
          if (p.mX[east] < 0.0) wall(p.mX[east], p.tX[east], p.lX[east], p.at(fe + 1, b + 2), true, 1.0);
        }
        if (fn >= 1 && fn <= T) {
          const std::size_t north = static_cast<std::size_t>(fn * T + b);
          if (p.mY[north] < 0.0) wall(p.mY[north], p.tY[north], p.lY[north], p.at(b + 2, fn + 1), false, 1.0);
        }
      }
      double* out = &outflow[static_cast<std::size_t>(s) * kBoundaries];
      for (int b = 0; b < T; ++b)
        for (int a = 0; a < T; ++a) {
          const std::size_t l = static_cast<std::size_t>(b * T + a);
          const int i = i0 + a, j = j0 + b;
          if (i >= grid_.nx || j >= grid_.ny) {
            dUdt[base + l] = dUdt[base + cpt + l] = dUdt[base + 2 * cpt + l] = 0.0;
            continue;
          }
          const std::size_t e = p.at(a + 2, b + 2);
          const std::size_t xl = static_cast<std::size_t>(b * (T + 1) + a), xr = xl + 1;
          const std::size_t ys = static_cast<std::size_t>(b * T + a), yn = ys + static_cast<std::size_t>(T);
          const CellGeometry& cg = *p.geo[e];
          const double H = p.H[e], h = p.h[e], ux = p.ux[e], uy = p.uy[e];
          const double dH = -(p.mX[xr] - p.mX[xl]) * invX - (p.mY[yn] - p.mY[ys]) * invY;
          if (cg.outside) {  // what flows in leaves the run; the cell stays an empty neighbour
            out[static_cast<int>(OutflowBoundary::Outside)] += dH * grid_.dx * grid_.dy;
            dUdt[base + l] = dUdt[base + cpt + l] = dUdt[base + 2 * cpt + l] = 0.0;
            continue;
          }
          const double weight = H * cg.c * cg.c * (g + cg.curvature(ux, uy));
          dUdt[base + l] = dH;
          dUdt[base + cpt + l] = -(p.lX[xr] - p.rX[xl]) * invX - (p.tY[yn] - p.tY[ys]) * invY -
                                 cg.axy * h * p.shy[e] * invY - weight * cg.bx;
          dUdt[base + 2 * cpt + l] = -(p.tX[xr] - p.tX[xl]) * invX - (p.lY[yn] - p.rY[ys]) * invY -
                                     cg.axy * h * p.shx[e] * invX - weight * cg.by;
          if (i == 0) out[0] -= p.mX[xl] * grid_.dy;
          if (i == grid_.nx - 1) out[1] += p.mX[xr] * grid_.dy;
          if (j == 0) out[2] -= p.mY[ys] * grid_.dx;
          if (j == grid_.ny - 1) out[3] += p.mY[yn] * grid_.dx;
        }
    }
  }
  double* dOut = dUdt + (size() - kBoundaries);
  for (int k = 0; k < kBoundaries; ++k) dOut[k] = 0.0;
  for (int s = 0; s < slots; ++s)
    for (int k = 0; k < kBoundaries; ++k) dOut[k] += outflow[static_cast<std::size_t>(s * kBoundaries + k)];
}

void ShallowModel2D::applyFriction(double t, double dt, double* U) {
  applyFrictionImpulse(dt, U);
  prepare(t, U);
}

void ShallowModel2D::applyFrictionImpulse(double dt, double* U) const {
  const int T = layout_.size;
  const int slots = static_cast<int>(active_.size());
  const std::size_t cpt = static_cast<std::size_t>(layout_.cellsPerTile());
  const double g = params_.gravity, d = params_.particleDiameter;
#pragma omp parallel for schedule(static)
  for (int s = 0; s < slots; ++s) {
    const std::size_t base = 3 * static_cast<std::size_t>(s) * cpt, cb = static_cast<std::size_t>(s) * cpt;
    const int tile = active_[static_cast<std::size_t>(s)];
    const int i0 = layout_.originX(tile), j0 = layout_.originY(tile);
    const TileGeometry& tg = *geometry_[static_cast<std::size_t>(tile)];
    for (int b = 0; b < T; ++b)
      for (int a = 0; a < T; ++a) {
        if (i0 + a >= grid_.nx || j0 + b >= grid_.ny) continue;
        const std::size_t l = static_cast<std::size_t>(b * T + a);
        double& H = U[base + l];
        double& Mx = U[base + cpt + l];
        double& My = U[base + 2 * cpt + l];
        if (!(H > 0.0)) {  // dry (a negative round-off depth is removed)
          H = 0.0;
          Mx = My = 0.0;
          continue;
        }
        if (Mx == 0.0 && My == 0.0) continue;
        const CellGeometry& cg = tg.cell[l];
        const double h = cg.c * H;
        const double ux = uStartX_[cb + l], uy = uStartY_[cb + l];
        const double froude = cg.bedLength(ux, uy) / std::sqrt(g * h);
        const double kappa = params_.curvature ? cg.curvature(ux, uy) : 0.0;
        const double n = cg.c * (g + kappa);
        const double normal = n > 0.0 ? n : 0.0;
        const bool rest = rest_[cb + l] != 0;
        if (!rest && froude < params_.stickFroude) {
          if (cg.bedLength(Mx - mStartX_[cb + l], My - mStartY_[cb + l]) <= dt * friction_.muStatic(h / d) * normal * H) {
            Mx = My = 0.0;  // stick
            continue;
          }
        }
        const double mu = rest ? friction_.muStatic(h / d) : friction_.mu({h / d, froude, cg.c});
        const double reduction = dt * mu * normal * H;
        const double magnitude = cg.bedLength(Mx, My);
        if (magnitude <= reduction) {
          Mx = My = 0.0;
        } else {
          const double keep = 1.0 - reduction / magnitude;
          Mx *= keep;
          My *= keep;
        }
      }
  }
}

double ShallowModel2D::stableStep(const double* U, double cfl) const {
  const int T = layout_.size;
  const int slots = static_cast<int>(active_.size());
  const std::size_t cpt = static_cast<std::size_t>(layout_.cellsPerTile());
  const double alpha = params_.alpha, g = params_.gravity, K = params_.K;
  auto depth = [&](int i, int j) -> double {  // H at a cell; -1 outside the grid
    if (i < 0 || j < 0 || i >= grid_.nx || j >= grid_.ny) return -1.0;
    const int s = slotOf(layout_.tileOf(i, j));
    if (s < 0) return 0.0;
    return U[3 * static_cast<std::size_t>(s) * cpt + static_cast<std::size_t>((j % T) * T + i % T)];
  };
  double rate = 0.0, accel = 0.0;
#pragma omp parallel for schedule(static) reduction(max : rate, accel)
  for (int s = 0; s < slots; ++s) {
    const std::size_t base = 3 * static_cast<std::size_t>(s) * cpt;
    const int tile = active_[static_cast<std::size_t>(s)];
    const int i0 = layout_.originX(tile), j0 = layout_.originY(tile);
    const TileGeometry& tg = *geometry_[static_cast<std::size_t>(tile)];
    for (int b = 0; b < T; ++b)
      for (int a = 0; a < T; ++a) {
        const int i = i0 + a, j = j0 + b;
        const std::size_t l = static_cast<std::size_t>(b * T + a);
        if (i >= grid_.nx || j >= grid_.ny || !(U[base + l] > 0.0)) continue;
        const CellGeometry& cg = tg.cell[l];
        const double H = U[base + l], h = cg.c * H;
        const double ux = velocityOf(h, U[base + cpt + l], cg.c), uy = velocityOf(h, U[base + 2 * cpt + l], cg.c);
        const double w = depth(i - 1, j), e = depth(i + 1, j), so = depth(i, j - 1), n = depth(i, j + 1);
        // Next to a dry cell (or the edge) the HLL front speed is u + 2c.
        const double fx = (w > 0.0 && e > 0.0) ? 1.0 : 2.0, fy = (so > 0.0 && n > 0.0) ? 1.0 : 2.0;
        const double cx = std::sqrt(std::max(0.0, alpha * (alpha - 1.0) * ux * ux + cg.gEffX() * H));
        const double cy = std::sqrt(std::max(0.0, alpha * (alpha - 1.0) * uy * uy + cg.gEffY() * H));
        rate = std::max(rate, (std::fabs(alpha * ux) + fx * cx) / grid_.dx + (std::fabs(alpha * uy) + fy * cy) / grid_.dy);
        // Acceleration bound: gravity along the bed and the pressure gradient, per direction.
        auto h0 = [&](double v) { return v > 0.0 ? v : 0.0; };
        const double gxh = std::max(std::fabs(H - h0(w)), std::fabs(h0(e) - H)) * cg.c / grid_.dx;
        const double gyh = std::max(std::fabs(H - h0(so)), std::fabs(h0(n) - H)) * cg.c / grid_.dy;
        const double c2 = cg.c * cg.c, gp = K * g * cg.c;
        const double ax = c2 * g * std::fabs(cg.bx) + gp * ((1.0 - c2 * cg.bx * cg.bx) * gxh + c2 * std::fabs(cg.bx * cg.by) * gyh);
        const double ay = c2 * g * std::fabs(cg.by) + gp * ((1.0 - c2 * cg.by * cg.by) * gyh + c2 * std::fabs(cg.bx * cg.by) * gxh);
        accel = std::max(accel, ax / grid_.dx + ay / grid_.dy);
      }
  }
  if (rate <= 0.0 && accel <= 0.0) return std::numeric_limits<double>::infinity();
  return 2.0 * cfl / (rate + std::sqrt(rate * rate + 4.0 * accel * cfl));
}

std::vector<int> ShallowModel2D::neededTiles(const double* U) const {
  // Work over the active tiles only (a large grid must not cost a sweep per step): each tile
  // with material, and those of its 8 neighbours that its material comes within kReach cells
  // of. Within a step material moves at most one cell per Runge-Kutta stage (three), so a
  // neighbour farther than that stays dry until the next update.
  constexpr int kReach = 4;
  const int T = layout_.size;
  const std::size_t cpt = static_cast<std::size_t>(layout_.cellsPerTile());
  std::vector<int> need;
  for (std::size_t s = 0; s < active_.size(); ++s) {
    const double* H = U + 3 * s * cpt;
    int aLo = T, aHi = -1, bLo = T, bHi = -1;
    for (int b = 0; b < T; ++b)
      for (int a = 0; a < T; ++a)
        if (H[b * T + a] > 0.0) {
          aLo = std::min(aLo, a);
          aHi = std::max(aHi, a);
          bLo = std::min(bLo, b);
          bHi = std::max(bHi, b);
        }
    if (aHi < 0) continue;
    const bool west = aLo < kReach, east = aHi >= T - kReach, south = bLo < kReach, north = bHi >= T - kReach;
    layout_.forEachNeighbour(active_[s], [&](int n, int dx, int dy) {
      if ((dx < 0 && !west) || (dx > 0 && !east) || (dy < 0 && !south) || (dy > 0 && !north)) return;
      need.push_back(n);
    });
  }
  std::sort(need.begin(), need.end());
  need.erase(std::unique(need.begin(), need.end()), need.end());
  return need;
}

bool ShallowModel2D::updateActiveSet(const double* U, std::vector<double>& next) {
  if (!activeOptions_.enabled) return false;
  std::vector<int> need = neededTiles(U);
  bool grows = false;
  for (int t : need)
    if (slotOf(t) < 0) {
      grows = true;
      break;
    }
  const bool shrinks = need.size() < active_.size() && 4 * (active_.size() - need.size()) > active_.size();
  if (!grows && !shrinks) return false;
  std::vector<int> oldSlot(need.size(), -1);
  for (std::size_t k = 0; k < need.size(); ++k) oldSlot[k] = slotOf(need[k]);
  const std::size_t cpt = static_cast<std::size_t>(layout_.cellsPerTile());
  const std::size_t oldSize = static_cast<std::size_t>(size());
  setLayout(need);
  next.assign(static_cast<std::size_t>(size()), 0.0);
  for (std::size_t k = 0; k < need.size(); ++k) {
    const int o = oldSlot[k];
    if (o < 0) continue;
    std::copy(U + 3 * static_cast<std::size_t>(o) * cpt, U + 3 * (static_cast<std::size_t>(o) + 1) * cpt,
              next.begin() + static_cast<std::ptrdiff_t>(3 * k * cpt));
  }
  std::copy(U + oldSize - kBoundaries, U + oldSize, next.end() - kBoundaries);
  return true;
}

void ShallowModel2D::forEachCell(const double* U, const std::function<void(const CellState&)>& f) const {
  const int T = layout_.size;
  const std::size_t cpt = static_cast<std::size_t>(layout_.cellsPerTile());
  for (std::size_t s = 0; s < active_.size(); ++s) {
    const int tile = active_[s];
    const int i0 = layout_.originX(tile), j0 = layout_.originY(tile);
    const TileGeometry& tg = *geometry_[static_cast<std::size_t>(tile)];
    for (int b = 0; b < T; ++b)
      for (int a = 0; a < T; ++a) {
        const int i = i0 + a, j = j0 + b;
        if (i >= grid_.nx || j >= grid_.ny) continue;
        const std::size_t l = static_cast<std::size_t>(b * T + a);
        CellState c;
        c.i = i;
        c.j = j;
        c.geometry = &tg.cell[l];
        c.H = U[3 * s * cpt + l];
        c.Mx = U[(3 * s + 1) * cpt + l];
        c.My = U[(3 * s + 2) * cpt + l];
        c.h = c.geometry->c * c.H;
        c.ux = velocityOf(c.h, c.Mx, c.geometry->c);
        c.uy = velocityOf(c.h, c.My, c.geometry->c);
        c.speed = c.geometry->bedLength(c.ux, c.uy);
        f(c);
      }
  }
}

void ShallowModel2D::fields(const double* U, std::vector<double>& h, std::vector<double>& ux,
                            std::vector<double>& uy) const {
  const std::size_t n = static_cast<std::size_t>(grid_.cells());
  h.assign(n, 0.0);
  ux.assign(n, 0.0);
  uy.assign(n, 0.0);
  forEachCell(U, [&](const CellState& c) {
    const std::size_t k = static_cast<std::size_t>(grid_.index(c.i, c.j));
    h[k] = c.h;
    ux[k] = c.ux;
    uy[k] = c.uy;
  });
}

}  // namespace granflow::shallow
