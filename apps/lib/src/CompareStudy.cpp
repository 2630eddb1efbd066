#include "granflow/app/OutputLayout.hpp"
#include "granflow/app/CompareStudy.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <random>
#include <sstream>

#include "granflow/app/CsvTable.hpp"
#include "granflow/app/Hdf5File.hpp"
#include "granflow/app/InputError.hpp"
#include "granflow/app/OutputStage.hpp"
#include "granflow/app/Interrupt.hpp"
#include "granflow/app/Progress.hpp"
#include "granflow/app/RunRecord.hpp"
#include "granflow/app/Scene.hpp"
#include "granflow/flowrule/CalibrationSampler.hpp"
#include "granflow/flowrule/Error.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace granflow::app {

CompareOptions CompareOptions::fromScene(const Scene& scene) {
  CompareOptions o;
  o.ars = scene.reals("compare", "ar_list");
  if (o.ars.empty()) scene.fail("compare", "ar_list", "needs at least one aspect ratio");
  for (std::size_t i = 0; i < o.ars.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (o.ars[i] == o.ars[j]) scene.fail("compare", "ar_list", "AR " + std::to_string(o.ars[i]) + " is listed twice (each AR once)");
  o.samples = static_cast<int>(scene.integer("compare", "samples"));
  o.seed = static_cast<unsigned long long>(scene.integer("compare", "seed"));
  o.calibrationUncertainty = scene.flag("compare", "calibration_uncertainty");
  o.volumeRelErr = scene.real("compare", "volume_rel_err");
  o.dRelErr = scene.real("compare", "d_rel_err");
  return o;
}

const std::vector<std::string>& CompareMetrics::names() {
  static const std::vector<std::string> n{"runout_m", "deposit_length_m", "max_thickness_m",
                                          "com_travel_m", "angle_of_reach_deg", "stop_time_s"};
  return n;
}

std::vector<double> CompareMetrics::values() const {
  return {runout, depositLength, maxThickness, comTravel, angleOfReach, stopTime};
}

namespace {

CompareMetrics metricsOf(const shallow::RunoutSummary& s) {
  return {s.runoutDistance, s.depositLength, s.maxThickness, s.comTravel, s.angleOfReachDeg, s.stopTime};
}

}  // namespace

MetricStatistics metricStatistics(std::vector<double> v) {
  MetricStatistics st;
  if (v.empty()) return st;
  double sum = 0.0;
  for (double x : v) sum += x;
  st.mean = sum / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - st.mean) * (x - st.mean);
  st.sd = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  std::sort(v.begin(), v.end());
  auto pct = [&](double p) {
    const double pos = p * static_cast<double>(v.size() - 1);
    const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
    const std::size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
  };
  st.p05 = pct(0.05);
  st.p95 = pct(0.95);
  return st;
}

std::vector<CompareDraw> compareDraws(const CompareOptions& o, const std::shared_ptr<const flowrule::Calibration>& nominal) {
  std::vector<CompareDraw> draws(static_cast<std::size_t>(o.samples));
  const flowrule::CalibrationSampler sampler(*nominal);
  for (int k = 0; k < o.samples; ++k) {
    std::seed_seq seq{o.seed, static_cast<unsigned long long>(k)};
    std::mt19937_64 rng(seq);
    std::normal_distribution<double> unit(0.0, 1.0);
    CompareDraw& d = draws[static_cast<std::size_t>(k)];
    d.calibration = o.calibrationUncertainty ? std::make_shared<flowrule::Calibration>(sampler.draw(rng)) : nominal;
    // Lognormal factors with mean 1 and the given relative spread (log-sd = rel err).
    const double zv = unit(rng), zd = unit(rng);
    d.volumeFactor = std::exp(o.volumeRelErr * zv - 0.5 * o.volumeRelErr * o.volumeRelErr);
    d.dFactor = std::exp(o.dRelErr * zd - 0.5 * o.dRelErr * o.dRelErr);
  }
  return draws;
}

void checkCompareArs(const Scene& scene, const SceneCalibration& calibration, const CompareOptions& o) {
  for (double ar : o.ars) {
    try {
      (void)calibration.calibration->at(ar, calibration.options);
    } catch (const flowrule::FlowruleError& e) {
      scene.fail("compare", "ar_list", e.what());
    }
  }
}

bool hasFlowRuleBeta(const flowrule::FrictionLawSpec& spec) {
  return spec.kind == flowrule::FrictionLawKind::Eq7 || spec.kind == flowrule::FrictionLawKind::PouliquenForterre;
}

void runCompareTasks(long tasks, bool showProgress, const std::function<void(long)>& task) {
  std::atomic<long> done{0};
  std::string error;
  Progress progress("compare", static_cast<double>(tasks), "runs");
#pragma omp parallel for schedule(dynamic, 1)
  for (long t = 0; t < tasks; ++t) {
    if (interruptSignal()) continue;  // stopping: the tasks left are skipped
    try {
      task(t);
    } catch (const Interrupted&) {
      // Reported once, after the loop.
    } catch (const std::exception& e) {
#pragma omp critical
      if (error.empty()) error = e.what();
    }
    const long finished = ++done;
#ifdef _OPENMP
    if (showProgress && omp_get_thread_num() == 0) progress.update(static_cast<double>(finished));
#else
    if (showProgress) progress.update(static_cast<double>(finished));
#endif
  }
  progress.finish();
  throwIfInterrupted("compare stopped after " + std::to_string(done.load()) + " of " + std::to_string(tasks) +
                     " runs; it keeps no checkpoint, so run it again. No output was written");
  if (!error.empty()) throw InputError("compare: a run failed: " + error);
}

CompareResult runCompare(const Scene& scene, const RunoutScenario& base, const CompareOptions& o, bool showProgress) {
  const auto start = std::chrono::steady_clock::now();
  const flowrule::Calibration& nominalCal = *base.calibration.calibration;
  checkCompareArs(scene, base.calibration, o);
  // Draw k: a calibration and the release/particle factors, shared by every AR.
  const std::vector<CompareDraw> draws = compareDraws(o, base.calibration.calibration);

  CompareResult result;
  result.threads = threadCount();
  const int nar = static_cast<int>(o.ars.size());
  result.perAR.resize(static_cast<std::size_t>(nar));
  for (int a = 0; a < nar; ++a) {
    result.perAR[static_cast<std::size_t>(a)].AR = o.ars[static_cast<std::size_t>(a)];
    result.perAR[static_cast<std::size_t>(a)].samples.resize(static_cast<std::size_t>(o.samples));
  }
  // Tasks: k = -2 fixed-beta nominal, k = -1 nominal, k >= 0 Monte Carlo draws.
  const long tasks = static_cast<long>(nar) * (o.samples + 2);
  const bool shapeLaw = hasFlowRuleBeta(base.frictionSpec);
  const double firstBeta = nominalCal.at(o.ars.front(), base.calibration.options).beta();
  std::vector<char> hitEnd(static_cast<std::size_t>(tasks), 0), lost(static_cast<std::size_t>(tasks), 0);
  runCompareTasks(tasks, showProgress, [&](long task) {
    const int a = static_cast<int>(task % nar);
    const int k = static_cast<int>(task / nar) - 2;
    RunoutScenario sc = base;
    sc.run.recordSnapshots = false;  // compare writes none
    flowrule::FrictionLawSpec spec = base.frictionSpec;
    spec.AR = o.ars[static_cast<std::size_t>(a)];
    const flowrule::Calibration* cal = &nominalCal;
    if (k >= 0) {
      const CompareDraw& d = draws[static_cast<std::size_t>(k)];
      cal = d.calibration.get();
      sc.release.volume *= d.volumeFactor;
      sc.model.particleDiameter *= d.dFactor;
      sc.model.velocityEpsilon *= d.volumeFactor;
      sc.run.coveredDepth *= d.volumeFactor;
    }
    if (k == -2 && shapeLaw) spec.flowRule.betaOverride = firstBeta;
    sc.friction = flowrule::makeFrictionLaw(spec, *cal);
    RunoutResult r = runScenario(sc, false);
    CompareArResult& out = result.perAR[static_cast<std::size_t>(a)];
    hitEnd[static_cast<std::size_t>(task)] = r.summary.atRest ? 0 : 1;
    lost[static_cast<std::size_t>(task)] = r.summary.lowerBound ? 1 : 0;
    if (k == -2) {
      out.fixedBetaMetrics = metricsOf(r.summary);
      out.betaFixed = firstBeta;
    } else if (k == -1) {
      out.nominalMetrics = metricsOf(r.summary);
      out.nominal = std::move(r);
      if (shapeLaw) out.beta = nominalCal.at(spec.AR, base.calibration.options).beta();
    } else {
      out.samples[static_cast<std::size_t>(k)] = metricsOf(r.summary);
    }
  });
  for (long task = 0; task < tasks; ++task) {
    auto& ar = result.perAR[static_cast<std::size_t>(task % nar)];
    const long k = task / nar - 2;  // -2: beta held, -1: nominal, >= 0: sample k
    if (k == -2) continue;          // the fixed-beta run is a diagnostic, not a sample
    ar.stoppedByEndTime += hitEnd[static_cast<std::size_t>(task)];
    ar.lostMass += lost[static_cast<std::size_t>(task)];
    if (k >= 0) {
      ar.sampleNotAtRest.resize(ar.samples.size(), 0);
      ar.sampleLostMass.resize(ar.samples.size(), 0);
      ar.sampleNotAtRest[static_cast<std::size_t>(k)] = hitEnd[static_cast<std::size_t>(task)];
      ar.sampleLostMass[static_cast<std::size_t>(k)] = lost[static_cast<std::size_t>(task)];
    }
  }
  for (auto& ar : result.perAR) ar.statistics = statisticsPerMetric(ar.samples);
  result.runs = tasks;
  result.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

void writeCompare(OutputStage& stage, const RunoutScenario& base, const CompareOptions& o, const CompareResult& res,
                  const RunRecord& record) {
  const auto& names = CompareMetrics::names();
  std::vector<std::string> cols{"AR", "beta", "runout_m_beta_fixed", "runs_not_at_rest", "runs_lost_mass"};
  for (const auto& n : names) {
    cols.push_back(n);
    cols.push_back(n + "_sd");
    cols.push_back(n + "_p05");
    cols.push_back(n + "_p95");
  }
  CsvWriter csv(cols);
  record.write(csv);
  std::ostringstream how;
  how << "value: nominal calibration; _sd, _p05, _p95: over " << o.samples << " Monte Carlo samples (seed " << o.seed
      << "; calibration " << (o.calibrationUncertainty ? "sampled" : "fixed") << ", release volume +-"
      << o.volumeRelErr * 100 << " %, d +-" << o.dRelErr * 100 << " %)";
  csv.comment(how.str());
  csv.comment("runout_m_beta_fixed: nominal run with beta held at the first AR's value (the beta effect is runout_m - runout_m_beta_fixed)");
  csv.comment("runs_not_at_rest, runs_lost_mass: of the nominal run and the samples, those still moving at t_end_s (their metrics are the "
              "front's then) and those whose mass partly left the mesh (their runout is a lower bound); they stay in the value, sd "
              "and percentiles, which are then lower bounds too");
  for (const auto& ar : res.perAR) {
    std::vector<double> row{ar.AR, ar.beta, ar.fixedBetaMetrics.runout, static_cast<double>(ar.stoppedByEndTime),
                            static_cast<double>(ar.lostMass)};
    const auto v = ar.nominalMetrics.values();
    for (std::size_t m = 0; m < names.size(); ++m) {
      row.push_back(v[m]);
      const auto& st = ar.statistics[m];
      row.push_back(st.sd);
      row.push_back(st.p05);
      row.push_back(st.p95);
    }
    csv.row(row);
  }
  stage.writeText("compare.csv", csv.str());

  // Deposits and fronts of the nominal runs, for the figures.
  CsvWriter dep({"AR", "x", "z", "h_initial", "deposit_depth", "h_final"});
  record.write(dep);
  dep.comment("the nominal run of each AR; x: horizontal position in m, z: bed elevation in m; h_initial, deposit_depth: "
              "thickness normal to the bed in m");
  dep.comment("h_final: deprecated, the same as deposit_depth (removed in the next release)");
  CsvWriter fronts({"AR", "t", "front_x"});
  record.write(fronts);
  fronts.comment("the nominal run of each AR; t in s; front_x: horizontal position of the front in m (run.edge_volume_fraction "
                 "of the volume beyond it)");
  for (const auto& ar : res.perAR) {
    for (int i = 0; i < base.mesh.cells; ++i) {
      const double s = base.mesh.center(i);
      dep.row({ar.AR, base.topography->horizontal(s), base.topography->elevation(s),
               ar.nominal.initialDepth[static_cast<std::size_t>(i)], ar.nominal.finalDepth[static_cast<std::size_t>(i)],
               ar.nominal.finalDepth[static_cast<std::size_t>(i)]});
    }
    const auto& r = ar.nominal.record;
    for (std::size_t k = 0; k < r.time.size(); ++k) fronts.row({ar.AR, r.time[k], base.topography->horizontal(r.front[k])});
  }
  stage.writeText("compare_deposits.csv", dep.str());
  stage.writeText("compare_fronts.csv", fronts.str());

  Hdf5Writer h5(stage.stage("compare.h5"), compareLayout1D());
  record.write(h5, "/");
  h5.attribute("/", "uncertainty", how.str());
  h5.attribute("/", "runs", static_cast<double>(res.runs));
  h5.dataset("/AR", o.ars);
  {
    // As compare.csv's columns of the same names.
    std::vector<double> beta, fixed, notAtRest, lostMass;
    for (const auto& ar : res.perAR) {
      beta.push_back(ar.beta);
      fixed.push_back(ar.fixedBetaMetrics.runout);
      notAtRest.push_back(static_cast<double>(ar.stoppedByEndTime));
      lostMass.push_back(static_cast<double>(ar.lostMass));
    }
    h5.dataset("/beta", beta);
    h5.dataset("/nominal/runout_m_beta_fixed", fixed);
    h5.dataset("/runs_not_at_rest", notAtRest);
    h5.dataset("/runs_lost_mass", lostMass);
  }
  std::vector<double> x;
  for (int i = 0; i < base.mesh.cells; ++i) x.push_back(base.topography->horizontal(base.mesh.center(i)));
  h5.dataset("/mesh/x", x);
  const unsigned long long nar = res.perAR.size(), ns = static_cast<unsigned long long>(o.samples);
  for (std::size_t m = 0; m < names.size(); ++m) {
    std::vector<double> nominal, samples;
    for (const auto& ar : res.perAR) {
      nominal.push_back(ar.nominalMetrics.values()[m]);
      for (const auto& s : ar.samples) samples.push_back(s.values()[m]);
    }
    h5.dataset("/nominal/" + names[m], nominal);
    h5.dataset("/samples/" + names[m], samples, {nar, ns});
  }
  {
    // Per sample: 1 when it hit t_end_s still moving / when mass left the mesh (see compare.csv).
    std::vector<double> notAtRest, lostMass;
    for (const auto& ar : res.perAR)
      for (std::size_t k = 0; k < ar.samples.size(); ++k) {
        notAtRest.push_back(k < ar.sampleNotAtRest.size() ? ar.sampleNotAtRest[k] : 0.0);
        lostMass.push_back(k < ar.sampleLostMass.size() ? ar.sampleLostMass[k] : 0.0);
      }
    h5.dataset("/samples/not_at_rest", notAtRest, {nar, ns});
    h5.dataset("/samples/lost_mass", lostMass, {nar, ns});
  }
  for (const auto& ar : res.perAR) {
    std::ostringstream g;
    g << "/runs/AR_" << std::fixed << std::setprecision(2) << ar.AR;
    h5.dataset(g.str() + "/deposit_h", ar.nominal.finalDepth);
    h5.dataset(g.str() + "/time", ar.nominal.record.time);
    h5.dataset(g.str() + "/front_s", ar.nominal.record.front);
    h5.attribute(g.str() + "/deposit_h", "stop_reason", ar.nominal.record.stopReason);
  }
  h5.close();
}

}  // namespace granflow::app
