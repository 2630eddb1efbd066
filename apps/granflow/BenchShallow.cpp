// granflow bench shallow: which time integrator to trust, measured. A work-precision table
// (error against wall time and right-hand-side evaluations) for every method x tolerance x
// mesh on (1) the Mangeney et al. (2000) dam break (analytic reference) and (2) a release that
// comes to rest (reference: the default method on a 16x finer mesh), plus the cost of the
// default method per cell update and of the SUNDIALS path against a bare loop of the same
// scheme.
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <sstream>

#include "Commands.hpp"
#include "granflow/app/CsvTable.hpp"
#include "granflow/app/Figures.hpp"
#include "granflow/app/OutputStage.hpp"
#include "granflow/app/RunRecord.hpp"
#include "granflow/app/RunoutScenario.hpp"
#include "granflow/app/Scene.hpp"
#include "granflow/shallow/Release.hpp"

namespace granflow::cli {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kDeg = std::numbers::pi / 180.0;

struct MethodCase {
  shallow::TimeMethod method;
  double tolerance;  // 0 for fixed-step methods
  std::string label() const {
    std::ostringstream s;
    s << shallow::timeMethodName(method);
    if (tolerance > 0.0) s << " rtol=" << tolerance;
    return s.str();
  }
};

std::vector<MethodCase> methodCases(bool quick) {
  using shallow::TimeMethod;
  std::vector<MethodCase> m{{TimeMethod::SspRk3, 0.0}, {TimeMethod::SspRk2, 0.0}, {TimeMethod::ForwardEuler, 0.0},
                            {TimeMethod::ErkAdaptive, 1e-3}, {TimeMethod::Imex, 1e-3}, {TimeMethod::Cvode, 1e-3}};
  if (!quick) {
    m.push_back({TimeMethod::ErkAdaptive, 1e-5});
    m.push_back({TimeMethod::Imex, 1e-5});
    m.push_back({TimeMethod::Cvode, 1e-5});
  }
  return m;
}

struct Row {
  std::string problem, method;
  int cells = 0;
  double error = 0.0, error2 = 0.0, wall = 0.0;
  long rhs = 0, steps = 0;
};

// Mangeney dam break, theta 35, delta 25, h0 1 m, t = 1 s.
Row damBreak(const MethodCase& mc, int cells) {
  const double theta = 35.0 * kDeg, delta = 25.0 * kDeg, h0 = 1.0, tEnd = 1.0, g = 9.81;
  const double m = g * (std::sin(theta) - std::cos(theta) * std::tan(delta));
  const double c0 = std::sqrt(g * h0 * std::cos(theta));
  const shallow::SlopeToPlane slope(theta, 1e4, 0.0, 0.0);
  const flowrule::CoulombFriction coulomb(std::tan(delta));
  const shallow::Mesh mesh{-6.0, 18.0 / cells, cells};
  shallow::Boundary inflow{shallow::BoundaryKind::Inflow, [=](double t, double& h, double& q) { h = h0; q = h0 * m * t; }};
  shallow::ShallowModel model(mesh, slope, coulomb, shallow::ModelParameters{}, {shallow::hllFlux, shallow::Limiter::Minmod},
                              inflow, shallow::Boundary{});
  std::vector<double> U(static_cast<std::size_t>(model.size()), 0.0);
  for (int i = 0; i < cells; ++i) U[static_cast<std::size_t>(i)] = mesh.center(i) < 0.0 ? h0 : 0.0;
  shallow::TimeOptions t;
  t.method = mc.method;
  t.maxStep = 1.0;
  if (mc.tolerance > 0.0) t.relativeTolerance = mc.tolerance;
  t.absoluteTolerance = 1e-6;
  const auto start = Clock::now();
  const auto integ = shallow::makeIntegrator(model, U, 0.0, t);
  while (integ->time() < tEnd) integ->step(tEnd);
  Row r;
  r.problem = "dam_break";
  r.method = mc.label();
  r.cells = cells;
  r.wall = std::chrono::duration<double>(Clock::now() - start).count();
  for (int i = 0; i < cells; ++i) {
    const double s = mesh.center(i);
    const double xA = 0.5 * m * tEnd * tEnd - c0 * tEnd, xB = 0.5 * m * tEnd * tEnd + 2.0 * c0 * tEnd;
    double h = 0.0;
    if (s <= xA) h = h0;
    else if (s <= xB) { const double a = 2.0 * c0 - s / tEnd + 0.5 * m * tEnd; h = a * a / (9.0 * g * std::cos(theta)); }
    r.error += std::fabs(integ->state()[i] - h) * mesh.ds;
  }
  const auto st = integ->statistics();
  r.rhs = st.rhsEvaluations + st.implicitRhsEvaluations;
  r.steps = st.steps;
  return r;
}

app::RunoutScenario restScenario(int cells, const MethodCase& mc) {
  std::vector<std::string> set{"material.ar=1.5", "numerics.cells=" + std::to_string(cells),
                               "numerics.method=" + std::string(shallow::timeMethodName(mc.method)), "run.t_end_s=20"};
  if (mc.tolerance > 0.0) {
    std::ostringstream s;
    s << "numerics.rtol=" << mc.tolerance;
    set.push_back(s.str());
  }
  const app::Scene scene = app::Scene::load({}, app::RunoutScenario::sections(), set);
  return app::buildRunoutScenario(scene);
}

struct CostRow {
  int cells = 0;
  long steps = 0;
  double sundials = 0.0, bare = 0.0;
};

// The default scheme (SSPRK3 + stage/step friction projections) as a plain loop, over the
// work range as the SUNDIALS path is.
double bareLoop(shallow::ShallowModel& model, std::vector<double> U, int steps, double cfl) {
  const std::size_t n = U.size();
  std::vector<double> k(n), u1(n), u2(n);
  const auto start = Clock::now();
  double t = 0.0;
  model.setSettledSkipping(true);
  model.trackActiveRange(true, 0.0, U.data());
  shallow::ShallowModel::CellRange work;
  const int cells = model.mesh().cells;
  auto each = [&](auto body) {  // h and q of the cells the step updates, then the outflow volume
    for (int i = work.begin; i < work.end; ++i) {
      body(static_cast<std::size_t>(i));
      body(static_cast<std::size_t>(cells + i));
    }
    body(static_cast<std::size_t>(2 * cells));
  };
  for (int s = 0; s < steps; ++s) {
    work = model.workRange();
    const double dt = model.stableStep(U.data(), cfl, 1.0);
    model.rhs(t, U.data(), k.data());
    each([&](std::size_t i) { u1[i] = U[i] + dt * k[i]; });
    model.applyFrictionImpulse(dt, u1.data());
    model.rhs(t + dt, u1.data(), k.data());
    each([&](std::size_t i) { u2[i] = 0.75 * U[i] + 0.25 * (u1[i] + dt * k[i]); });
    model.applyFrictionImpulse(0.5 * dt, u2.data());
    model.rhs(t + 0.5 * dt, u2.data(), k.data());
    each([&](std::size_t i) { U[i] = U[i] / 3.0 + 2.0 / 3.0 * (u2[i] + dt * k[i]); });
    t += dt;
    model.applyFriction(t, dt, U.data());
  }
  return std::chrono::duration<double>(Clock::now() - start).count();
}

CostRow cost(int cells, int steps) {
  const double theta = 35.0 * kDeg;
  const shallow::SlopeToPlane topo(theta, 50.0, 10.0, 50.0);
  const flowrule::CoulombFriction coulomb(0.45);
  const shallow::Mesh mesh{0.0, topo.length() / cells, cells};
  shallow::ShallowModel model(mesh, topo, coulomb, shallow::ModelParameters{}, {shallow::hllFlux, shallow::Limiter::Minmod},
                              shallow::Boundary{}, shallow::Boundary{});
  const auto U0 = shallow::releaseState(mesh, {shallow::Release::Shape::Cap, 20.0, 20.0, 20.0});
  CostRow r;
  r.cells = cells;
  r.steps = steps;
  // Interleaved, bare first, the best of two each: the first run of a process pays for page
  // faults and the clock ramping up, which a fixed order would charge to one side.
  r.sundials = r.bare = 1e300;
  for (int k = 0; k < 2; ++k) {
    r.bare = std::min(r.bare, bareLoop(model, U0, steps, 0.45));
    const auto start = Clock::now();
    shallow::ErkIntegrator integ(model, U0, 0.0, shallow::TimeMethod::SspRk3, 0.45, 1.0);
    for (int s = 0; s < steps; ++s) integ.step(1e9);
    r.sundials = std::min(r.sundials, std::chrono::duration<double>(Clock::now() - start).count());
  }
  return r;
}

int runBenchShallow(const std::string& out, bool quick) {
  const app::RunRecord record(commandLine(), "");
  const auto methods = methodCases(quick);
  std::vector<Row> rows;
  const std::vector<int> damMeshes = quick ? std::vector<int>{100, 200} : std::vector<int>{200, 400, 800};
  std::cout << "1. Mangeney dam break (theta 35, delta 25, t = 1 s): L1 error of h (m^2)\n"
            << std::left << std::setw(24) << "method" << std::setw(8) << "cells" << std::setw(14) << "L1 error"
            << std::setw(12) << "wall (s)" << std::setw(10) << "RHS" << "steps\n";
  for (int cells : damMeshes)
    for (const auto& mc : methods) {
      rows.push_back(damBreak(mc, cells));
      const Row& r = rows.back();
      std::cout << std::setw(24) << r.method << std::setw(8) << r.cells << std::setw(14) << std::setprecision(4)
                << r.error << std::setw(12) << r.wall << std::setw(10) << r.rhs << r.steps << "\n";
    }

  const std::vector<int> restMeshes = quick ? std::vector<int>{125, 250} : std::vector<int>{250, 500, 1000};
  const int refCells = 16 * restMeshes.front() * (quick ? 1 : 1);
  std::cout << "\n2. Release coming to rest (default lab scene, AR 1.5): errors against ssprk3 on " << refCells
            << " cells\n";
  const app::RunoutResult ref = app::runScenario(restScenario(refCells, methods.front()), false);
  std::cout << "   reference: runout " << ref.summary.runoutDistance << " m, stopped (" << ref.record.stopReason
            << ") at " << ref.summary.stopTime << " s\n"
            << std::setw(24) << "method" << std::setw(8) << "cells" << std::setw(14) << "runout err (m)"
            << std::setw(16) << "deposit L1 (m2)" << std::setw(12) << "wall (s)" << std::setw(10) << "RHS" << "stop\n";
  for (int cells : restMeshes)
    for (const auto& mc : methods) {
      const app::RunoutScenario sc = restScenario(cells, mc);
      const auto start = Clock::now();
      const app::RunoutResult res = app::runScenario(sc, false);
      Row r;
      r.problem = "release_to_rest";
      r.method = mc.label();
      r.cells = cells;
      r.wall = std::chrono::duration<double>(Clock::now() - start).count();
      r.error = std::fabs(res.summary.runoutDistance - ref.summary.runoutDistance);
      const int block = refCells / cells;
      for (int i = 0; i < cells; ++i) {
        double avg = 0.0;
        for (int b = 0; b < block; ++b) avg += ref.finalDepth[static_cast<std::size_t>(i * block + b)] / block;
        r.error2 += std::fabs(res.finalDepth[static_cast<std::size_t>(i)] - avg) * sc.mesh.ds;
      }
      r.rhs = res.record.statistics.rhsEvaluations + res.record.statistics.implicitRhsEvaluations;
      r.steps = res.record.statistics.steps;
      rows.push_back(r);
      std::cout << std::setw(24) << r.method << std::setw(8) << r.cells << std::setw(14) << r.error << std::setw(16)
                << r.error2 << std::setw(12) << r.wall << std::setw(10) << r.rhs << res.record.stopReason << "\n";
    }

  std::cout << "\n3. Cost of the default method (ssprk3 + friction projection), Coulomb release on 35 deg\n"
            << std::setw(10) << "cells" << std::setw(8) << "steps" << std::setw(20) << "cell-updates/s" << std::setw(18)
            << "SUNDIALS / bare\n";
  std::vector<CostRow> costs;
  for (int cells : quick ? std::vector<int>{10000} : std::vector<int>{1000, 10000, 100000}) {
    costs.push_back(cost(cells, quick ? 300 : (cells >= 100000 ? 200 : 1000)));
    const auto& c = costs.back();
    std::cout << std::setw(10) << c.cells << std::setw(8) << c.steps << std::setw(20) << std::setprecision(3)
              << static_cast<double>(c.cells) * static_cast<double>(c.steps) / c.sundials << std::setw(18)
              << c.sundials / c.bare << "\n";
  }

  app::OutputStage stage(out);
  app::CsvWriter csv({"problem_id", "cells", "error", "error2", "wall_s", "rhs_evaluations", "steps"});
  record.write(csv);
  csv.comment("problem_id: 0 dam break (error: L1 of h), 1 release to rest (error: runout, error2: deposit L1)");
  std::ostringstream legend;
  for (std::size_t k = 0; k < methods.size(); ++k) legend << k << "=" << methods[k].label() << "; ";
  csv.comment("methods in row order per mesh: " + legend.str());
  app::CsvWriter lab({"problem", "method", "cells"});
  std::string names;
  for (const auto& r : rows) {
    csv.row({r.problem == "dam_break" ? 0.0 : 1.0, static_cast<double>(r.cells), r.error, r.error2, r.wall,
             static_cast<double>(r.rhs), static_cast<double>(r.steps)});
    names += r.problem + "," + r.method + "," + std::to_string(r.cells) + "\n";
  }
  stage.writeText("bench_shallow.csv", csv.str());
  stage.writeText("bench_shallow_labels.csv", "problem,method,cells\n" + names);
  app::CsvWriter costCsv({"cells", "steps", "sundials_s", "bare_s", "cell_updates_per_s", "ratio"});
  record.write(costCsv);
  for (const auto& c : costs)
    costCsv.row({static_cast<double>(c.cells), static_cast<double>(c.steps), c.sundials, c.bare,
                 static_cast<double>(c.cells) * static_cast<double>(c.steps) / c.sundials, c.sundials / c.bare});
  stage.writeText("bench_shallow_cost.csv", costCsv.str());
  for (const auto& p : stage.commit()) std::cout << "wrote " << p.string() << "\n";
  if (app::drawFigure("bench_shallow_figures.py", {out}, std::cerr)) std::cout << "figure: " << out << "/bench_shallow.png\n";
  return 0;
}

}  // namespace

void addBenchShallow(CLI::App& bench, Runner& run) {
  auto* cmd = bench.add_subcommand("shallow", "work-precision of the shallow solver's time integrators, and its cost");
  auto out = std::make_shared<std::string>("out/bench_shallow");
  auto quick = std::make_shared<bool>(false);
  auto section = std::make_shared<std::string>("all");
  cmd->add_option("--out", *out, "output directory");
  cmd->add_flag("--quick", *quick, "a few seconds' version (fewer methods and meshes)");
  cmd->add_option("--section", *section, "1d, 2d or all")->check(CLI::IsMember({"1d", "2d", "all"}));
  cmd->callback([&run, out, quick, section] {
    run = [out, quick, section] {
      if (*section != "2d" && runBenchShallow(*out, *quick) != 0) return 1;
      return *section == "1d" ? 0 : runBenchShallow2D(*out + (*section == "all" ? "/2d" : ""), *quick);
    };
  });
}

void addBenchCommand(CLI::App& app, Runner& run) {
  auto* bench = app.add_subcommand("bench", "benchmarks (speed and accuracy; results for the README)");
  bench->require_subcommand(1);
  addBenchShallow(*bench, run);
  addBenchDem(*bench, run);
  addBenchSteady(*bench, run);
}

}  // namespace granflow::cli
