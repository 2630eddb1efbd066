// granflow bench shallow, 2-D section (docs/shallow-2d.md): work-precision on the elliptic cap,
// cell-updates per second at 1e4-1e6 wet cells on 1 and 2 threads, the SUNDIALS path against
// a bare loop of the same scheme, and a release on a 1e7-cell grid against the same release on
// a grid cropped to its path.
#include <omp.h>

#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <numbers>

#include "Commands.hpp"
#include "granflow/app/CsvTable.hpp"
#include "granflow/app/OutputStage.hpp"
#include "granflow/app/RunRecord.hpp"
#include "granflow/shallow/EllipticCap.hpp"
#include "granflow/shallow/Integrator2D.hpp"

namespace granflow::cli {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kDeg = std::numbers::pi / 180.0;

double seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

// A uniform 0.2 m layer over an n x n block of a 35 deg plane (Coulomb 0.45: it flows), with a
// margin of dry tiles around it: n^2 wet cells.
struct Layer {
  shallow::InclinedPlaneSurface plane{35.0 * kDeg, std::numeric_limits<double>::infinity(), 0.0, {}};
  flowrule::CoulombFriction law{0.45};
  shallow::Grid2D grid;
  std::vector<double> h;
  explicit Layer(int n, int margin = 32) {
    grid = shallow::Grid2D{0.0, 0.0, 0.05, 0.05, n + 2 * margin, n + 2 * margin};
    h.assign(static_cast<std::size_t>(grid.cells()), 0.0);
    for (int j = margin; j < margin + n; ++j)
      for (int i = margin; i < margin + n; ++i) h[static_cast<std::size_t>(grid.index(i, j))] = 0.2;
  }
};

// The default scheme (SSPRK3 with stage and step friction, the active set after each step) as a
// plain loop over std::vector, for the cost of going through SUNDIALS.
double bareLoop2D(shallow::ShallowModel2D& model, std::vector<double> U, int steps, double cfl) {
  std::vector<double> k, u1, u2, next;
  const auto start = Clock::now();
  double t = 0.0;
  model.prepare(0.0, U.data());
  for (int s = 0; s < steps; ++s) {
    const std::size_t n = U.size();
    k.resize(n);
    u1.resize(n);
    u2.resize(n);
    const double dt = std::min(model.stableStep(U.data(), cfl), 0.05);
    model.rhs(t, U.data(), k.data());
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) u1[i] = U[i] + dt * k[i];
    model.applyFrictionImpulse(dt, u1.data());
    model.rhs(t + dt, u1.data(), k.data());
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) u2[i] = 0.75 * U[i] + 0.25 * (u1[i] + dt * k[i]);
    model.applyFrictionImpulse(0.5 * dt, u2.data());
    model.rhs(t + 0.5 * dt, u2.data(), k.data());
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) U[i] = U[i] / 3.0 + 2.0 / 3.0 * (u2[i] + dt * k[i]);
    t += dt;
    model.applyFriction(t, dt, U.data());
    if (model.updateActiveSet(U.data(), next)) {
      U.swap(next);
      model.prepare(t, U.data());
    }
  }
  return seconds(start);
}

struct ThroughputRow {
  int wet = 0, threads = 0, steps = 0;
  double sundials = 0.0, bare = 0.0;
  long rhs = 0;
};

ThroughputRow throughput(int n, int threads, int steps, bool withBare) {
  omp_set_num_threads(threads);
  Layer layer(n);
  ThroughputRow r;
  r.wet = n * n;
  r.threads = threads;
  r.steps = steps;
  // Interleaved, bare first, the best of two each (a fixed order charges the first run's page
  // faults and clock ramp to one side).
  r.sundials = r.bare = 1e300;
  for (int k = 0; k < 2; ++k) {
    if (withBare) {
      shallow::ShallowModel2D fresh(layer.grid, layer.plane, layer.law, shallow::ModelParameters{},
                                    {shallow::hllFlux, shallow::Limiter::Minmod});
      r.bare = std::min(r.bare, bareLoop2D(fresh, fresh.initialState(layer.h), steps, 0.45));
    }
    shallow::ShallowModel2D model(layer.grid, layer.plane, layer.law, shallow::ModelParameters{},
                                  {shallow::hllFlux, shallow::Limiter::Minmod});
    const std::vector<double> U0 = model.initialState(layer.h);
    shallow::ErkIntegrator2D integ(model, U0, 0.0, shallow::TimeOptions{}, threads);
    const auto start = Clock::now();
    for (int s = 0; s < steps; ++s) integ.step(1e9);
    r.sundials = std::min(r.sundials, seconds(start));
    r.rhs = integ.statistics().rhsEvaluations;
  }
  return r;
}

// The cap released at rest on a 30 deg plane, run to 0.5 s, on a square grid of side `side`
// cells of 0.05 m (its path lies near the grid's centre) or on the grid cropped to the path.
double capOnGrid(int side, bool crop, long& cells, int& tiles, long& resizes) {
  const double dx = 0.05, theta = 30.0 * kDeg;
  const shallow::SurfaceFrame frame{0.0, 0.0, 0.0};
  const shallow::InclinedPlaneSurface plane(theta, std::numeric_limits<double>::infinity(), 0.0, frame);
  const flowrule::CoulombFriction law(0.3);
  // The path at 0.5 s lies within xi in [-1.2, 2.5] m, eta in [-1.6, 1.6] m.
  const double x0 = crop ? -1.6 : -0.5 * side * dx, y0 = crop ? -2.0 : -0.5 * side * dx;
  const int nx = crop ? static_cast<int>(std::ceil(4.6 / dx)) : side, ny = crop ? static_cast<int>(std::ceil(4.0 / dx)) : side;
  const shallow::Grid2D grid{x0, y0, dx, dx, nx, ny};
  cells = static_cast<long>(grid.cells());
  shallow::ShallowModel2D model(grid, plane, law, shallow::ModelParameters{}, {shallow::hllFlux, shallow::Limiter::Minmod});
  std::vector<double> h(static_cast<std::size_t>(grid.cells()), 0.0);
  const double hmax = 2.0 * 0.5 / (std::numbers::pi * 0.7);
  for (int j = 0; j < grid.ny; ++j) {
    const double e = grid.yc(j);
    if (std::fabs(e) >= 0.7) continue;
    for (int i = 0; i < grid.nx; ++i) {
      const double s = grid.xc(i) / std::cos(theta);
      const double r = s * s + (e / 0.7) * (e / 0.7);
      if (r < 1.0) h[static_cast<std::size_t>(grid.index(i, j))] = hmax * (1.0 - r);
    }
  }
  const auto start = Clock::now();
  const std::vector<double> U0 = model.initialState(h);
  shallow::ErkIntegrator2D integ(model, U0, 0.0, shallow::TimeOptions{});
  tiles = 0;
  while (integ.time() < 0.5 - 1e-12) {
    integ.step(0.5);
    tiles = std::max(tiles, model.activeTileCount());
  }
  resizes = integ.resizes();
  return seconds(start);
}

}  // namespace

int runBenchShallow2D(const std::string& out, bool quick) {
  const app::RunRecord record(commandLine(), "");
  app::OutputStage stage(out);
  std::cout << "4. 2-D: frictionless elliptic cap on 30 deg, t = 0.5 s: errors against its ODEs\n"
            << std::left << std::setw(10) << "method" << std::setw(8) << "dx (m)" << std::setw(10) << "cells"
            << std::setw(12) << "centre" << std::setw(12) << "a" << std::setw(12) << "b" << std::setw(10) << "steps"
            << "wall (s)\n";
  app::CsvWriter wp({"method_id", "dx_m", "cells", "centre_error", "a_error", "b_error", "steps", "wall_s"});
  record.write(wp);
  wp.comment("method_id: 0 ssprk3, 1 ssprk2; errors relative (a, b signed: numerical / ODE - 1)");
  omp_set_num_threads(1);
  for (shallow::TimeMethod m : {shallow::TimeMethod::SspRk3, shallow::TimeMethod::SspRk2})
    for (double dx : quick ? std::vector<double>{0.1} : std::vector<double>{0.1, 0.05, 0.025}) {
      shallow::EllipticCapCase c;
      c.dx = dx;
      c.t = 0.5;
      c.method = m;
      const auto start = Clock::now();
      const shallow::EllipticCapErrors e = shallow::runEllipticCap(c);
      const double wall = seconds(start);
      std::cout << std::setw(10) << shallow::timeMethodName(m) << std::setw(8) << dx << std::setw(10) << e.cells
                << std::setw(12) << std::setprecision(3) << e.centre << std::setw(12) << e.a << std::setw(12) << e.b
                << std::setw(10) << e.steps << wall << "\n";
      wp.row({m == shallow::TimeMethod::SspRk3 ? 0.0 : 1.0, dx, static_cast<double>(e.cells), e.centre, e.a, e.b,
              static_cast<double>(e.steps), wall});
    }
  stage.writeText("bench_shallow2d_cap.csv", wp.str());

  std::cout << "\n5. 2-D cost: a flowing layer (35 deg, Coulomb 0.45), ssprk3\n"
            << std::setw(12) << "wet cells" << std::setw(9) << "threads" << std::setw(8) << "steps" << std::setw(22)
            << "cell-updates/s" << std::setw(16) << "speed-up" << "SUNDIALS / bare\n";
  app::CsvWriter tp({"wet_cells", "threads", "steps", "sundials_s", "bare_s", "cell_updates_per_s", "speedup", "ratio"});
  record.write(tp);
  const int maxThreads = std::max(1, omp_get_num_procs());
  for (int n : quick ? std::vector<int>{100} : std::vector<int>{100, 316, 1000}) {
    const int steps = quick ? 20 : (n >= 1000 ? 10 : n >= 316 ? 40 : 200);
    double one = 0.0;
    for (int threads : maxThreads >= 2 ? std::vector<int>{1, 2} : std::vector<int>{1}) {
      const ThroughputRow r = throughput(n, threads, steps, true);
      if (threads == 1) one = r.sundials;
      const double rate = static_cast<double>(r.wet) * r.steps / r.sundials;
      std::cout << std::setw(12) << r.wet << std::setw(9) << threads << std::setw(8) << steps << std::setw(22)
                << std::setprecision(3) << rate << std::setw(16) << one / r.sundials << r.sundials / r.bare << "  (" << r.rhs
                << " RHS)\n";
      tp.row({static_cast<double>(r.wet), static_cast<double>(threads), static_cast<double>(steps), r.sundials, r.bare,
              rate, one / r.sundials, r.sundials / r.bare});
    }
  }
  omp_set_num_threads(maxThreads);
  stage.writeText("bench_shallow2d_cost.csv", tp.str());

  std::cout << "\n6. 2-D active set: the cap to 0.5 s on a large grid against the grid cropped to its path\n";
  app::CsvWriter as({"grid_cells", "wall_s", "cropped_cells", "cropped_wall_s", "ratio"});
  record.write(as);
  omp_set_num_threads(1);
  const int side = quick ? 1000 : 3163;  // 1e6 or 1e7 cells
  long big = 0, small = 0, resizesBig = 0, resizesSmall = 0;
  int tilesBig = 0, tilesSmall = 0;
  // Interleaved: cropped, large, cropped, large; the best of each.
  double tBig = 1e300, tSmall = 1e300;
  for (int k = 0; k < 2; ++k) {
    tSmall = std::min(tSmall, capOnGrid(side, true, small, tilesSmall, resizesSmall));
    tBig = std::min(tBig, capOnGrid(side, false, big, tilesBig, resizesBig));
  }
  std::cout << "   " << big << " cells: " << std::setprecision(3) << tBig << " s (at most " << tilesBig << " active tiles, "
            << resizesBig << " resizes); cropped to " << small << " cells: " << tSmall << " s (" << tilesSmall << " tiles, "
            << resizesSmall << " resizes); ratio " << tBig / tSmall << "\n";
  as.row({static_cast<double>(big), tBig, static_cast<double>(small), tSmall, tBig / tSmall});
  omp_set_num_threads(maxThreads);
  stage.writeText("bench_shallow2d_active.csv", as.str());
  for (const auto& p : stage.commit()) std::cout << "wrote " << p.string() << "\n";
  return 0;
}

}  // namespace granflow::cli
