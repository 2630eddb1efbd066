#include "granflow/app/OutputLayout.hpp"
#include "granflow/app/RunoutScenario.hpp"

#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <numbers>
#include <sstream>

#include "granflow/app/CsvTable.hpp"
#include "granflow/app/FileDigest.hpp"
#include "granflow/app/Hdf5File.hpp"
#include "granflow/app/InputError.hpp"
#include "granflow/app/Interrupt.hpp"
#include "granflow/app/OutputStage.hpp"
#include "granflow/app/Progress.hpp"
#include "granflow/app/RunRecord.hpp"
#include "granflow/app/Runout2D.hpp"
#include "granflow/app/Scene.hpp"
#include "granflow/shallow/ShallowError.hpp"

namespace granflow::app {

const std::vector<std::string>& RunoutScenario::sections() {
  static const std::vector<std::string> s{"calibration", "material", "topography", "grid", "release",
                                          "model", "numerics", "run", "maps", "output"};
  return s;
}

RunoutPhysics runoutPhysics(const Scene& scene) {
  RunoutPhysics p;
  p.calibration = calibrationFromScene(scene);
  p.model.gravity = scene.real("model", "gravity");
  p.frictionSpec = frictionSpecFromScene(scene, p.calibration, p.model.gravity);
  p.friction = frictionLawFromScene(scene, p.calibration, p.model.gravity);
  p.model.alpha = scene.real("model", "alpha");
  p.model.K = scene.real("model", "K");
  p.model.curvature = scene.flag("model", "curvature");
  p.model.particleDiameter = scene.real("material", "d_m");
  const std::string& flux = scene.text("numerics", "flux");
  p.scheme.flux = flux == "rusanov" ? shallow::rusanovFlux : shallow::hllFlux;
  const std::string& lim = scene.text("numerics", "limiter");
  p.scheme.limiter = lim == "none" ? shallow::Limiter::None
                     : lim == "vanleer" ? shallow::Limiter::VanLeer : shallow::Limiter::Minmod;
  p.time.method = shallow::parseTimeMethod(scene.text("numerics", "method"));
  p.time.cfl = scene.real("numerics", "cfl");
  p.time.maxStep = scene.real("numerics", "max_step_s");
  p.time.relativeTolerance = scene.real("numerics", "rtol");
  p.time.regularisationVelocity = scene.real("numerics", "regularisation_velocity_m_s");
  return p;
}

shallow::RunoutOptions runoutStopping(const Scene& scene) {
  shallow::RunoutOptions o;
  o.endTime = scene.real("run", "t_end_s");
  o.stopKineticFraction = scene.real("run", "stop_ke_fraction");
  o.outputInterval = scene.real("run", "output_interval_s");
  return o;
}

RunoutScenario buildRunoutScenario(const Scene& scene) {
  if (isRunout2D(scene))
    scene.fail("topography", "kind", "\"" + scene.text("topography", "kind") +
                                         "\" is a 2-D surface: granflow runout runs it; this command runs 1-D scenes");
  checkRunoutDimension(scene, false);
  RunoutScenario sc;
  constexpr double kDeg = std::numbers::pi / 180.0;
  const std::string& kind = scene.text("topography", "kind");
  try {
    if (kind == "slope_to_plane") {
      sc.topography = std::make_shared<shallow::SlopeToPlane>(
          scene.real("topography", "slope_angle_deg") * kDeg, scene.real("topography", "slope_length_m"),
          scene.real("topography", "transition_radius_m"), scene.real("topography", "runout_length_m"));
    } else {
      const std::string& file = scene.text("topography", "profile_file");
      if (file.empty()) scene.fail("topography", "profile_file", "kind = \"profile\" needs a CSV file with columns x,z");
      CsvTable t;
      try {
        t = readCsv(file, {"x", "z"});
        sc.profileDigest = fileDigest(file);
      } catch (const InputError& e) {
        scene.fail("topography", "profile_file", e.what());
      }
      std::vector<double> x, z;
      for (const auto& r : t.rows) {
        x.push_back(r[static_cast<std::size_t>(t.column("x"))]);
        z.push_back(r[static_cast<std::size_t>(t.column("z"))]);
      }
      try {
        sc.topography = std::make_shared<shallow::PolylineProfile>(x, z);
      } catch (const shallow::ProfilePointError& e) {
        scene.fail("topography", "profile_file", t.where(e.point()) + ": " + e.what());
      }
    }
  } catch (const shallow::ShallowError& e) {
    scene.fail("topography", "kind", e.what());
  }

  RunoutPhysics physics = runoutPhysics(scene);
  sc.calibration = std::move(physics.calibration);
  sc.frictionSpec = physics.frictionSpec;
  sc.friction = physics.friction;
  sc.model = physics.model;
  sc.scheme = physics.scheme;
  sc.time = physics.time;
  const int cells = static_cast<int>(scene.integer("numerics", "cells"));
  sc.mesh = shallow::Mesh{0.0, sc.topography->length() / cells, cells};
  sc.time.absoluteTolerance = scene.real("numerics", "atol_fraction") * scene.real("release", "volume_m2") /
                              scene.real("release", "length_m");
  sc.release.shape = scene.text("release", "shape") == "box" ? shallow::Release::Shape::Box : shallow::Release::Shape::Cap;
  sc.release.volume = scene.real("release", "volume_m2");
  sc.release.center = scene.real("release", "center_m");
  sc.release.length = scene.real("release", "length_m");
  const double half = 0.5 * sc.release.length;
  if (sc.release.center - half < 0.0 || sc.release.center + half > sc.topography->length()) {
    std::ostringstream s;
    s << "the release [" << sc.release.center - half << ", " << sc.release.center + half
      << "] m must lie on the topography [0, " << sc.topography->length() << "] m";
    scene.fail("release", "center_m", s.str());
  }
  if (sc.release.length < 4.0 * sc.mesh.ds)
    scene.fail("release", "length_m", "the release must span at least 4 cells (cell size " +
                                          std::to_string(sc.mesh.ds) + " m): raise numerics.cells");
  sc.model.velocityEpsilon = 1e-8 * sc.release.maxDepth();

  sc.run = runoutStopping(scene);
  sc.run.coveredDepth = scene.real("run", "arrival_depth_fraction") * sc.release.maxDepth();
  sc.run.edgeVolumeFraction = scene.real("run", "edge_volume_fraction");
  sc.run.stations = scene.reals("run", "stations_m");
  for (double s : sc.run.stations)
    if (s >= sc.topography->length())
      scene.fail("run", "stations_m", "a station at " + std::to_string(s) + " m lies beyond the topography (" +
                                          std::to_string(sc.topography->length()) + " m)");
  sc.cost = estimateRunoutCost(scene, sc);  // refuses a run that cannot finish or whose snapshots cannot fit
  return sc;
}

RunoutResult runScenario(const RunoutScenario& sc, bool showProgress) {
  const auto start = std::chrono::steady_clock::now();
  shallow::ShallowModel model(sc.mesh, *sc.topography, *sc.friction, sc.model, sc.scheme, shallow::Boundary{},
                              shallow::Boundary{});
  const std::vector<double> U0 = shallow::releaseState(sc.mesh, sc.release);
  const auto integrator = shallow::makeIntegrator(model, U0, 0.0, sc.time);
  shallow::TimeIntegrator& integ = *integrator;
  Progress progress("runout", sc.run.endTime, "sim s");
  RunoutResult r;
  const double v0 = shallow::diagnose(model, U0.data(), sc.run.coveredDepth, sc.run.edgeVolumeFraction).volume;
  r.record = shallow::runRunout(integ, sc.run, [&](double t, const shallow::FlowDiagnostics& d) {
    // A runout takes seconds to minutes: it keeps no checkpoint, and stops at once.
    if (interruptSignal())
      throwIfInterrupted("the runout stopped at t = " + std::to_string(t) + " s; it keeps no checkpoint, so run it again. No output was written");
    if (!showProgress) return;
    progress.update(t, std::function<std::string()>([&] {
      std::ostringstream now;
      now << std::setprecision(4) << "front s = " << d.front << " m, volume " << d.volume / v0 * 100.0 << " % of the release";
      if (d.outflow > 0.0) now << " (" << d.outflow / v0 * 100.0 << " % out)";
      now << ", max speed " << d.maxSpeed << " m/s";
      return now.str();
    }));
  });
  progress.finish();
  r.initialDepth.assign(U0.begin(), U0.begin() + sc.mesh.cells);
  r.finalDepth.assign(integ.state(), integ.state() + sc.mesh.cells);
  r.summary = shallow::summarize(*sc.topography, sc.mesh, r.record, r.initialDepth, r.finalDepth);
  r.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::string restSentence(bool atRest, const std::string& stopReason, double stopTime, double finalMaxSpeed,
                         double finalKineticFraction) {
  std::ostringstream m;
  m << std::setprecision(3);
  if (atRest) m << "at rest (" << stopReason << ") at t = " << stopTime << " s";
  else
    m << "NOT AT REST at t_end_s = " << stopTime << " s: max speed " << finalMaxSpeed << " m/s, kinetic energy "
      << finalKineticFraction << " of its peak; the runout is where the front was then, not where it stops";
  return m.str();
}

std::string honestStops(const RunoutResult& res) {
  const auto& s = res.summary;
  const auto& r = res.record;
  std::ostringstream m;
  m << std::setprecision(3) << restSentence(s.atRest, r.stopReason, s.stopTime, s.finalMaxSpeed, s.finalKineticFraction);
  if (s.lowerBound)
    m << "; " << 100.0 * s.outflowFraction << " % of the release LEFT THE MESH through the " << r.outflowThrough << " end from t = "
      << r.outflowStart << " s: the runout is a lower bound (extend the topography)";
  return m.str();
}

void writeRunout(OutputStage& stage, const RunoutScenario& sc, const RunoutResult& res, const RunRecord& record) {
  const auto& r = res.record;
  const auto& s = res.summary;
  const int n = sc.mesh.cells;
  std::vector<double> sPos, xPos, zPos, theta;
  for (int i = 0; i < n; ++i) {
    const double c = sc.mesh.center(i);
    sPos.push_back(c);
    xPos.push_back(sc.topography->horizontal(c));
    zPos.push_back(sc.topography->elevation(c));
    theta.push_back(sc.topography->theta(c) * 180.0 / std::numbers::pi);
  }
  const std::vector<std::pair<std::string, double>> summary{
      {"runout_distance_m", s.runoutDistance}, {"front_initial_s_m", s.frontInitial},
      {"front_final_s_m", s.frontFinal}, {"deposit_length_m", s.depositLength},
      {"max_thickness_m", s.maxThickness}, {"com_travel_m", s.comTravel},
      {"angle_of_reach_deg", s.angleOfReachDeg}, {"travel_angle_deg", s.travelAngleDeg}, {"stop_time_s", s.stopTime},
      {"volume_balance_error", s.volumeError}, {"steps", static_cast<double>(r.statistics.steps)},
      {"rhs_evaluations", static_cast<double>(r.statistics.rhsEvaluations)}, {"wall_time_s", res.wallSeconds},
      {"at_rest", s.atRest ? 1.0 : 0.0}, {"final_max_speed_m_s", s.finalMaxSpeed},
      {"final_kinetic_energy_fraction", s.finalKineticFraction}, {"outflow_fraction", s.outflowFraction},
      {"outflow_start_s", r.outflowStart}, {"runout_is_lower_bound", s.lowerBound ? 1.0 : 0.0}};
  {
    std::ostringstream csv;
    csv << record.csvComments() << "# granflow runout summary; stop reason: " << r.stopReason
        << "; law: " << sc.friction->describe() << "\n"
        << "# " << honestStops(res) << "\n"
        << "# units in the key names: _m along s or horizontal as named, _s, _deg, _m_s; thickness normal to the bed; "
           "fractions of the released volume per unit width\n"
        << "key,value\n" << std::setprecision(10);
    for (const auto& [k, v] : summary) csv << k << "," << v << "\n";
    stage.writeText("summary.csv", csv.str());
  }
  CsvWriter ts({"t", "front", "rear", "volume", "outflow", "kinetic_energy", "max_speed"});
  record.write(ts);
  ts.comment("lengths in m along s; volume per unit width m^2; kinetic energy per unit density and width m^4/s^2");
  for (std::size_t k = 0; k < r.time.size(); ++k)
    ts.row({r.time[k], r.front[k], r.rear[k], r.volume[k], r.outflow[k], r.kineticEnergy[k], r.maxSpeed[k]});
  stage.writeText("timeseries.csv", ts.str());
  // One vocabulary with the 2-D maps (peak_depth, peak_speed, deposit_depth); h_final, max_depth
  // and max_speed repeat them under their old names for one release (docs/data-contracts.md).
  CsvWriter dep({"s", "x", "z", "theta_deg", "h_initial", "deposit_depth", "peak_depth", "peak_speed", "h_final", "max_depth",
                 "max_speed"});
  record.write(dep);
  dep.comment("deprecated columns: h_final = deposit_depth, max_depth = peak_depth, max_speed = peak_speed (removed in the next release)");
  for (int i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    dep.row({sPos[k], xPos[k], zPos[k], theta[k], res.initialDepth[k], res.finalDepth[k], r.maxDepthEnvelope[k],
             r.maxSpeedEnvelope[k], res.finalDepth[k], r.maxDepthEnvelope[k], r.maxSpeedEnvelope[k]});
  }
  stage.writeText("deposit.csv", dep.str());
  CsvWriter st({"s", "x", "arrival_time"});
  record.write(st);
  st.comment("s: station along the bed in m; x: its horizontal position in m; arrival_time in s, when h first exceeded "
             "run.arrival_depth_fraction of the release's maximum depth (nan: never)");
  for (std::size_t k = 0; k < sc.run.stations.size(); ++k)
    st.row({sc.run.stations[k], sc.topography->horizontal(sc.run.stations[k]), r.arrivalTime[k]});
  stage.writeText("stations.csv", st.str());

  Hdf5Writer h5(stage.stage("runout.h5"), runoutLayout1D());
  record.write(h5, "/");
  h5.attribute("/", "friction_law", sc.friction->describe());
  h5.attribute("/", "stop_reason", r.stopReason);
  if (!sc.profileDigest.empty()) h5.attribute("/", "profile_file_digest", sc.profileDigest);
  h5.dataset("/mesh/s", sPos);
  h5.dataset("/mesh/x", xPos);
  h5.dataset("/mesh/z", zPos);
  h5.dataset("/mesh/theta_deg", theta);
  h5.dataset("/snapshots/t", r.snapshotTimes);
  std::vector<double> hs, us;
  for (std::size_t k = 0; k < r.snapshotTimes.size(); ++k) {
    hs.insert(hs.end(), r.snapshotDepth[k].begin(), r.snapshotDepth[k].end());
    us.insert(us.end(), r.snapshotVelocity[k].begin(), r.snapshotVelocity[k].end());
  }
  const unsigned long long nt = r.snapshotTimes.size(), nc = static_cast<unsigned long long>(n);
  h5.dataset("/snapshots/h", hs, {nt, nc});
  h5.dataset("/snapshots/u", us, {nt, nc});
  h5.dataset("/time_series/t", r.time);
  h5.dataset("/time_series/front", r.front);
  h5.dataset("/time_series/rear", r.rear);
  h5.dataset("/time_series/volume", r.volume);
  h5.dataset("/time_series/outflow", r.outflow);
  h5.dataset("/time_series/kinetic_energy", r.kineticEnergy);
  h5.dataset("/time_series/max_speed", r.maxSpeed);
  h5.dataset("/peak/depth", r.maxDepthEnvelope);
  h5.dataset("/peak/speed", r.maxSpeedEnvelope);
  // The old names, for one release.
  h5.dataset("/envelopes/max_depth", r.maxDepthEnvelope);
  h5.dataset("/envelopes/max_speed", r.maxSpeedEnvelope);
  h5.attribute("/envelopes", "deprecated", "the same as /peak/depth and /peak/speed; removed in the next release");
  h5.dataset("/deposit/h", res.finalDepth);
  h5.dataset("/stations/s", sc.run.stations);
  h5.dataset("/stations/arrival_time", r.arrivalTime);
  h5.group("/summary");
  for (const auto& [k, v] : summary) h5.attribute("/summary", k, v);
  h5.attribute("/summary", "stop_reason", r.stopReason);
  h5.attribute("/summary", "outflow_through", r.outflowThrough.empty() ? std::string("none") : r.outflowThrough);
  h5.attribute("/summary", "note", honestStops(res));
  h5.group("/solver");
  h5.attribute("/solver", "method", std::string(shallow::timeMethodName(sc.time.method)));
  h5.attribute("/solver", "cfl", sc.time.cfl);
  h5.attribute("/solver", "rtol", sc.time.relativeTolerance);
  h5.attribute("/solver", "atol", sc.time.absoluteTolerance);
  h5.attribute("/solver", "implicit_rhs_evaluations", static_cast<double>(r.statistics.implicitRhsEvaluations));
  h5.attribute("/solver", "nonlinear_iterations", static_cast<double>(r.statistics.nonlinearIterations));
  h5.attribute("/solver", "linear_iterations", static_cast<double>(r.statistics.linearIterations));
  h5.attribute("/solver", "error_test_failures", static_cast<double>(r.statistics.errorTestFailures));
  h5.attribute("/solver", "steps", static_cast<double>(r.statistics.steps));
  h5.attribute("/solver", "rhs_evaluations", static_cast<double>(r.statistics.rhsEvaluations));
  h5.attribute("/solver", "min_step_s", r.statistics.minStep);
  h5.attribute("/solver", "max_step_s", r.statistics.maxStep);
  h5.close();
}

}  // namespace granflow::app
