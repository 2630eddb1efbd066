#include "granflow/app/OutputLayout.hpp"
#include "granflow/app/CompareStudy2D.hpp"

#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "granflow/app/CsvTable.hpp"
#include "granflow/app/Hdf5File.hpp"
#include "granflow/app/InputError.hpp"
#include "granflow/app/OutputStage.hpp"
#include "granflow/app/RunRecord.hpp"
#include "granflow/app/Scene.hpp"

namespace granflow::app {

const std::vector<std::string>& CompareMetrics2D::names() {
  static const std::vector<std::string> n{"reach_length_m", "angle_of_reach_deg", "travel_angle_deg", "deposit_area_m2",
                                          "max_thickness_m", "stop_time_s", "outflow_fraction"};
  return n;
}

std::vector<double> CompareMetrics2D::values() const {
  return {reachLength, angleOfReach, travelAngle, depositArea, maxThickness, stopTime, outflowFraction};
}

CompareMetrics2D CompareMetrics2D::of(const shallow::RunoutSummary2D& s) {
  return {s.reachLength, s.angleOfReachDeg, s.travelAngleDeg, s.depositArea, s.maxThickness, s.stopTime, s.outflowFraction};
}

CompareResult2D runCompare2D(const Scene& scene, const Runout2DScenario& base, const CompareOptions& o, bool showProgress) {
  const auto start = std::chrono::steady_clock::now();
  const flowrule::Calibration& nominalCal = *base.physics.calibration.calibration;
  checkCompareArs(scene, base.physics.calibration, o);
  const std::vector<CompareDraw> draws = compareDraws(o, base.physics.calibration.calibration);
  const bool shapeLaw = hasFlowRuleBeta(base.physics.frictionSpec);
  CompareResult2D result;
  result.threads = threadCount();
  result.threshold = base.run.coveredDepth;
  const int nar = static_cast<int>(o.ars.size());
  const std::size_t cells = static_cast<std::size_t>(base.grid.cells());
  result.perAR.resize(static_cast<std::size_t>(nar));
  for (int a = 0; a < nar; ++a) {
    auto& r = result.perAR[static_cast<std::size_t>(a)];
    r.AR = o.ars[static_cast<std::size_t>(a)];
    r.samples.resize(static_cast<std::size_t>(o.samples));
    r.exceedance.assign(cells, 0.0);
    if (shapeLaw) r.beta = nominalCal.at(r.AR, base.physics.calibration.options).beta();
  }
  // Tasks: k = -2 nominal with beta held at the first AR's, k = -1 nominal, k >= 0 Monte Carlo
  // draws. Snapshots are not kept: one at the start and one at the end (output_interval = t_end).
  const double firstBeta = nominalCal.at(o.ars.front(), base.physics.calibration.options).beta();
  const long tasks = static_cast<long>(nar) * (o.samples + 2);
  std::vector<char> hitEnd(static_cast<std::size_t>(tasks), 0), lost(static_cast<std::size_t>(tasks), 0);
  runCompareTasks(tasks, showProgress, [&](long task) {
    const int a = static_cast<int>(task % nar);
    const int k = static_cast<int>(task / nar) - 2;
    Runout2DScenario sc = base;
    sc.run.outputInterval = sc.run.endTime;
    flowrule::FrictionLawSpec spec = base.physics.frictionSpec;
    spec.AR = o.ars[static_cast<std::size_t>(a)];
    const flowrule::Calibration* cal = &nominalCal;
    if (k >= 0) {
      const CompareDraw& d = draws[static_cast<std::size_t>(k)];
      cal = d.calibration.get();
      for (double& h : sc.releaseDepth) h *= d.volumeFactor;
      sc.releaseVolume *= d.volumeFactor;
      sc.releaseVolumeNormal *= d.volumeFactor;
      sc.releaseMaxDepth *= d.volumeFactor;
      sc.physics.model.particleDiameter *= d.dFactor;
      sc.physics.model.velocityEpsilon *= d.volumeFactor;
    }
    if (k == -2 && shapeLaw) spec.flowRule.betaOverride = firstBeta;
    sc.physics.friction = flowrule::makeFrictionLaw(spec, *cal);
    const Runout2DResult r = runScenario2D(sc, false);
    auto& out = result.perAR[static_cast<std::size_t>(a)];
    hitEnd[static_cast<std::size_t>(task)] = r.summary.atRest ? 0 : 1;
    lost[static_cast<std::size_t>(task)] = r.summary.lowerBound ? 1 : 0;
    if (k == -2) {
      out.fixedBeta = CompareMetrics2D::of(r.summary);
      out.betaFixed = shapeLaw ? firstBeta : 0.0;
    } else if (k == -1) {
      out.nominal = CompareMetrics2D::of(r.summary);
      out.nominalPeakDepth = r.record.peakDepth;
    } else {
      out.samples[static_cast<std::size_t>(k)] = CompareMetrics2D::of(r.summary);
      const double w = 1.0 / o.samples;
#pragma omp critical(exceedance)
      for (std::size_t c = 0; c < cells; ++c)
        if (r.record.peakDepth[c] > result.threshold) out.exceedance[c] += w;
    }
  });
  for (long task = 0; task < tasks; ++task) {
    auto& ar = result.perAR[static_cast<std::size_t>(task % nar)];
    if (task / nar == 0) continue;  // the fixed-beta run is a diagnostic, not a sample
    ar.notAtRest += hitEnd[static_cast<std::size_t>(task)];
    ar.lostMass += lost[static_cast<std::size_t>(task)];
  }
  for (auto& ar : result.perAR) ar.statistics = statisticsPerMetric(ar.samples);
  result.runs = tasks;
  result.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

void writeCompare2D(OutputStage& stage, const Runout2DScenario& base, const CompareOptions& o, const CompareResult2D& res,
                    const RunRecord& record) {
  const auto& names = CompareMetrics2D::names();
  std::vector<std::string> cols{"AR", "beta", "reach_length_m_beta_fixed", "runs_not_at_rest", "runs_lost_mass"};
  for (const auto& n : names)
    for (const char* suffix : {"", "_sd", "_p05", "_p95"}) cols.push_back(n + suffix);
  CsvWriter csv(cols);
  record.write(csv);
  std::ostringstream how;
  how << "value: nominal calibration; _sd, _p05, _p95: over " << o.samples << " Monte Carlo samples (seed " << o.seed
      << "; calibration " << (o.calibrationUncertainty ? "sampled" : "fixed") << ", release volume +-" << o.volumeRelErr * 100
      << " %, d +-" << o.dRelErr * 100 << " %)";
  csv.comment(how.str());
  csv.comment("lengths in m along the path (horizontal), angles in deg, area in m^2; reach: the farthest cell whose peak depth "
              "exceeded " + std::to_string(res.threshold) + " m, from the top of the release; reach_length_m_beta_fixed: the nominal "
              "run with beta held at the first AR's value (the beta effect is reach_length_m - reach_length_m_beta_fixed); "
              "runs_not_at_rest, runs_lost_mass: of "
              "the nominal run and the samples (their metrics stay in the statistics, which are then lower bounds)");
  for (const auto& ar : res.perAR) {
    std::vector<double> row{ar.AR, ar.beta, ar.fixedBeta.reachLength, static_cast<double>(ar.notAtRest),
                            static_cast<double>(ar.lostMass)};
    const auto v = ar.nominal.values();
    for (std::size_t m = 0; m < names.size(); ++m) {
      const auto& st = ar.statistics[m];
      row.insert(row.end(), {v[m], st.sd, st.p05, st.p95});
    }
    csv.row(row);
  }
  stage.writeText("compare.csv", csv.str());

  const auto& g = base.grid;
  const unsigned long long ny = static_cast<unsigned long long>(g.ny), nx = static_cast<unsigned long long>(g.nx);
  const unsigned long long nar = res.perAR.size(), ns = static_cast<unsigned long long>(o.samples);
  Hdf5Writer h5(stage.stage("compare.h5"), compareLayout2D());
  record.write(h5, "/");
  h5.attribute("/", "dimensions", 2.0);
  h5.attribute("/", "uncertainty", how.str());
  h5.attribute("/", "runs", static_cast<double>(res.runs));
  h5.attribute("/", "threshold_m", res.threshold);
  h5.dataset("/AR", o.ars);
  {
    std::vector<double> beta, fixed, notAtRest, lostMass;
    for (const auto& ar : res.perAR) {
      beta.push_back(ar.beta);
      fixed.push_back(ar.fixedBeta.reachLength);
      notAtRest.push_back(ar.notAtRest);
      lostMass.push_back(ar.lostMass);
    }
    h5.dataset("/beta", beta);
    h5.dataset("/nominal/reach_length_m_beta_fixed", fixed);
    h5.dataset("/runs_not_at_rest", notAtRest);
    h5.dataset("/runs_lost_mass", lostMass);
  }
  writeMesh2D(h5, g, *base.surface);
  h5.dataset("/initial/h", base.releaseDepth, {ny, nx});
  for (std::size_t m = 0; m < names.size(); ++m) {
    std::vector<double> nominal, samples;
    for (const auto& ar : res.perAR) {
      nominal.push_back(ar.nominal.values()[m]);
      for (const auto& s : ar.samples) samples.push_back(s.values()[m]);
    }
    h5.dataset("/nominal/" + names[m], nominal);
    h5.dataset("/samples/" + names[m], samples, {nar, ns});
  }
  for (const auto& ar : res.perAR) {
    std::ostringstream tag;
    tag << std::fixed << std::setprecision(2) << ar.AR;
    h5.dataset("/runs/AR_" + tag.str() + "/peak_depth", ar.nominalPeakDepth, {ny, nx});
    h5.dataset("/runs/AR_" + tag.str() + "/exceedance", ar.exceedance, {ny, nx});
  }
  h5.close();
  if (!base.terrain) return;
  std::map<std::string, std::string> meta = record.fields();
  meta.erase("scene");
  meta["uncertainty"] = how.str();
  for (const auto& ar : res.perAR) {
    std::ostringstream tag;
    tag << std::fixed << std::setprecision(2) << ar.AR;
    std::map<std::string, std::string> m = meta;
    m["quantity"] = "fraction of the " + std::to_string(o.samples) + " samples at AR " + tag.str() + " whose peak depth exceeded " +
                    std::to_string(res.threshold) + " m";
    writeGeoMaps(stage, "exceedance_AR" + tag.str(), base.terrain->geo, base.terrain->withNoData(ar.exceedance), m);
    m["quantity"] = "peak depth of the nominal run at AR " + tag.str() + ", m";
    writeGeoMaps(stage, "peak_depth_AR" + tag.str(), base.terrain->geo, base.terrain->withNoData(ar.nominalPeakDepth), m);
  }
}

}  // namespace granflow::app
