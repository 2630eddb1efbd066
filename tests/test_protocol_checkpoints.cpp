// Checkpoints, resume and warm starts of the protocols (docs/physics.md §6): a steady run
// interrupted in any phase (acceleration, approach, averaging with profiles or rod orientations)
// and an h_stop bisection interrupted within or between trials, continued from their saved
// engine state and progress, in memory or through a checkpoint file, give the uninterrupted
// run's result bit for bit; `granflow steady/hstop --resume` continue a run, `steady --from`
// starts one from a `granflow dem` or `hstop` checkpoint of the same chute and refuses another.
#include <catch2/catch.hpp>
#include <iostream>
#include <chrono>
#include <thread>

#include "Hdf5Damage.hpp"
#include "TestSupport.hpp"
#include "granflow/app/ContractTables.hpp"
#include "granflow/app/DemCheckpoint.hpp"
#include "granflow/app/Hdf5File.hpp"
#include "granflow/app/HstopCheckpoint.hpp"
#include "granflow/app/RunRecord.hpp"
#include "granflow/app/SteadyCheckpoint.hpp"
#include "granflow/dem/ChuteProtocols.hpp"

using namespace granflow;
using namespace granflow::test;
namespace fs = std::filesystem;

namespace {

struct Interrupted {};

struct Case {
  dem::Chute chute;
  dem::DemSettings settings;
  dem::SettledBed bed;
  dem::SteadySpec spec;
};

Case spheres() {
  Case c;
  dem::ChuteSpec s;
  s.L = 10.0;
  s.W = 4.0;
  s.H = 8.0;
  c.chute = dem::buildChute(s);
  c.settings = softChuteSettings(c.chute);
  c.bed = dem::pluviate(c.chute, c.settings, 40.0, 1e-6);
  c.spec.thetaDeg = 26.0;
  c.spec.accelerate = true;
  c.spec.accelerateAngleDeg = 40.0;
  c.spec.accelerateTau = 1.0;
  c.spec.maxTau = 16.0;
  c.spec.sampleIntervalTau = 0.1;
  c.spec.trendWindowTau = 3.0;
  c.spec.tolerance = 0.2;
  c.spec.averageTau = 3.0;
  c.spec.profiles = dem::ProfileSpec{2.0, 1.0, 0.2};
  return c;
}

Case rods() {
  Case c;
  dem::ChuteSpec s;
  s.aspectRatio = 1.5;
  s.L = 6.0;
  s.W = 3.0;
  s.H = 6.0;
  c.chute = dem::buildChute(s);
  c.settings = softChuteSettings(c.chute);
  c.bed = dem::pluviate(c.chute, c.settings, 40.0, 1e-6);
  c.spec.thetaDeg = 33.0;
  c.spec.maxTau = 30.0;
  c.spec.sampleIntervalTau = 0.1;
  c.spec.trendWindowTau = 3.0;
  c.spec.tolerance = 0.5;
  c.spec.averageTau = 3.0;
  c.spec.orientation = true;
  c.spec.observation = dem::ProfileSpec{2.0, 1.0, 0.2};
  return c;
}

/// Runs the protocol, stops it after `stopAt` samples, keeps (state, progress) there (through a
/// checkpoint file when `file` is set) and continues a new engine from them.
dem::SteadyResult interruptedRun(const Case& c, long stopAt, const fs::path& file, dem::SteadyPhase* stoppedIn) {
  dem::SteadyProgress start = dem::startSteady(c.spec, c.bed.H, 0);
  dem::DemSettings s = c.settings;
  s.gravity = dem::steadyGravity(c.spec, start);
  auto engine = dem::startEngine(c.bed.particles, c.bed.bodies, s);
  dem::EngineState saved;
  dem::SteadyProgress progress;
  long samples = 0;
  try {
    dem::runSteady(c.chute, *engine, c.spec, start, {}, [&](const dem::DemEngine& e, const dem::SteadyProgress& p) {
      if (++samples < stopAt) return;
      saved = e.state();
      progress = p;
      throw Interrupted{};
    });
    FAIL("the run ended before sample " << stopAt);
  } catch (const Interrupted&) {
  }
  *stoppedIn = progress.phase;
  if (!file.empty()) {
    const app::RunRecord record("test", "");
    const fs::path written = app::writeSteadyCheckpoint(file, saved, progress, record, "");
    auto back = app::readSteadyCheckpoint(written);
    saved = std::move(back.state);
    progress = std::move(back.progress);
  }
  s.gravity = dem::steadyGravity(c.spec, progress);
  dem::DemEngine resumed(saved, s);
  return dem::runSteady(c.chute, resumed, c.spec, progress);
}

void requireSame(const dem::SteadyResult& a, const dem::SteadyResult& b) {
  REQUIRE(a.status == b.status);
  REQUIRE(a.t == b.t);
  REQUIRE(a.useries == b.useries);
  REQUIRE(a.hseries == b.hseries);
  REQUIRE(a.ke == b.ke);
  CHECK(a.tSteady == b.tSteady);
  CHECK(a.averageEnd == b.averageEnd);
  CHECK(a.u.mean == b.u.mean);
  CHECK(a.u.stdError == b.u.stdError);
  CHECK(a.h.mean == b.h.mean);
  CHECK(a.froude == b.froude);
  CHECK(a.steps == b.steps);
  REQUIRE(a.errorVsTime.size() == b.errorVsTime.size());
  for (std::size_t k = 0; k < a.errorVsTime.size(); ++k) {
    CHECK(a.errorVsTime[k].averagedTau == b.errorVsTime[k].averagedTau);
    CHECK(a.errorVsTime[k].uErr == b.errorVsTime[k].uErr);
  }
  REQUIRE(a.profile.has_value() == b.profile.has_value());
  if (a.profile) {
    CHECK(a.profile->samples == b.profile->samples);
    CHECK(a.profile->u == b.profile->u);
    CHECK(a.profile->szz == b.profile->szz);
    CHECK(a.profile->sxz == b.profile->sxz);
    CHECK(a.profile->temperature == b.profile->temperature);
    CHECK(a.profile->kOmega == b.profile->kOmega);
  }
  REQUIRE(a.orientation.has_value() == b.orientation.has_value());
  if (a.orientation) {
    CHECK(a.orientation->count == b.orientation->count);
    CHECK(a.orientation->meanXz == b.orientation->meanXz);
    CHECK(a.orientation->orderXz == b.orientation->orderXz);
    CHECK(a.orientation->pdfXy == b.orientation->pdfXy);
  }
}

}  // namespace

TEST_CASE("A steady run continued from any phase equals the uninterrupted one bit for bit", "[dem][protocols][checkpoint]") {
  TempDir d;
  const bool rodCase = GENERATE(false, true);
  const Case c = rodCase ? rods() : spheres();
  INFO((rodCase ? "rods with orientation statistics" : "spheres with an acceleration phase and profiles"));
  const dem::SteadyResult whole = dem::runSteady(c.chute, c.bed, c.settings, c.spec);
  REQUIRE(whole.status == dem::SteadyStatus::Steady);  // so the averaging window is covered
  REQUIRE((rodCase ? whole.orientation.has_value() : whole.profile.has_value()));
  const long samples = static_cast<long>(whole.t.size());
  // One stop in each phase: early (acceleration for the spheres), mid-approach, mid-window.
  const long window = static_cast<long>(std::llround(c.spec.averageTau / c.spec.sampleIntervalTau));
  const std::vector<std::pair<long, dem::SteadyPhase>> stops = {
      {rodCase ? 15 : 5, rodCase ? dem::SteadyPhase::Approach : dem::SteadyPhase::Acceleration},
      {(samples - window) / 2 + 6, dem::SteadyPhase::Approach},
      {samples - window / 2, dem::SteadyPhase::Average}};
  for (const auto& [stopAt, phase] : stops)
    for (const bool throughFile : {false, true}) {
      if (phase != dem::SteadyPhase::Average && throughFile != (stopAt == stops[0].first)) continue;  // the window both ways, the rest once
      INFO("stopped after sample " << stopAt << " of " << samples << (throughFile ? ", through a checkpoint file" : ", in memory"));
      dem::SteadyPhase stoppedIn{};
      const auto resumed = interruptedRun(c, stopAt, throughFile ? d / ("ck" + std::to_string(stopAt)) : fs::path(), &stoppedIn);
      CHECK(stoppedIn == phase);
      requireSame(whole, resumed);
    }
}

TEST_CASE("granflow steady --resume continues a run, --from warm-starts from a dem checkpoint of the same chute", "[cli][protocols][checkpoint]") {
  TempDir d;
  const std::string chute =
      " --set contact.preset=smoke --set chute.length_d=10 --set chute.width_d=4 --set chute.thickness_d=8"
      " --set chute.settle_max_tau=40 --set output.figures=false --set chute.theta_deg=26";
  const std::string steady = "steady" + chute + " --set steady.max_tau=24 --set observables.profiles=true"
                             " --set observables.exclude_d=1 --set chute.checkpoint_interval_tau=1 --set output.dir=" + (d / "s").string();
  const auto first = runGranflow(steady);
  INFO(first.output);
  REQUIRE(first.status == 0);
  const auto row = dataRows(d / "s" / "steady.csv"), profiles = dataRows(d / "s" / "profiles.csv"), series = dataRows(d / "s" / "steady_timeseries.csv");
  const auto ckpts = app::checkpointsNewestFirst(d / "s" / "checkpoints");
  REQUIRE(ckpts.size() == 2);
  const double wallFirst = app::Hdf5Reader(d / "s" / "steady.h5").realAttribute("/", "wall_time_all_processes_s");

  SECTION("resumed from the older checkpoint: the same row, profiles and series; the wall time of both processes") {
    fs::remove(ckpts[0]);
    const auto r = runGranflow(steady + " --resume");
    INFO(r.output);
    REQUIRE(r.status == 0);
    CHECK_THAT(r.output, Catch::Contains("resuming from " + ckpts[1].string()));
    CHECK(dataRows(d / "s" / "steady.csv") == row);
    CHECK(dataRows(d / "s" / "profiles.csv") == profiles);
    CHECK(dataRows(d / "s" / "steady_timeseries.csv") == series);
    const app::Hdf5Reader h5(d / "s" / "steady.h5");
    CHECK(h5.stringAttribute("/", "resumed_from") == ckpts[1].string());
    CHECK(h5.realAttribute("/", "wall_time_all_processes_s") > 0.0);
    CHECK(h5.realAttribute("/", "wall_time_all_processes_s") < 4.0 * wallFirst + 1.0);
  }
  SECTION("another scene, or a dem command on these checkpoints, is refused") {
    const auto other = runGranflow(steady + " --set steady.average_tau=4 --resume");
    CHECK(other.status == 2);
    CHECK_THAT(other.output, Catch::Contains("the scene differs") && Catch::Contains("--from"));
    const auto dem = runGranflow("dem" + chute + " --set output.dir=" + (d / "s").string() + " --resume");
    CHECK(dem.status == 2);
    CHECK_THAT(dem.output, Catch::Contains("not of granflow dem"));
  }
  SECTION("a warm start from a granflow dem checkpoint keeps its settled H and names it") {
    const auto dem = runGranflow("dem" + chute + " --set chute.accelerate=false --set chute.t_end_tau=6 --set chute.checkpoint_interval_tau=3"
                                 " --set chute.snapshot_interval_tau=0 --set output.dir=" + (d / "d").string());
    INFO(dem.output);
    REQUIRE(dem.status == 0);
    const double settledH = app::Hdf5Reader(d / "d" / "dem.h5").realAttribute("/", "settled_H_d");
    const auto newest = app::checkpointsNewestFirst(d / "d" / "checkpoints").at(0);
    const auto warm = runGranflow("steady" + chute + " --set steady.max_tau=24 --set output.dir=" + (d / "w").string() + " --from " +
                                  (d / "d" / "checkpoints").string());
    INFO(warm.output);
    REQUIRE(warm.status == 0);
    CHECK_THAT(warm.output, Catch::Contains("warm start from " + newest.string()));
    CHECK(warm.output.find("settled:") == std::string::npos);  // no new pluviation
    const app::Hdf5Reader h5(d / "w" / "steady.h5");
    CHECK(h5.stringAttribute("/", "warm_start_from") == newest.string());
    CHECK(h5.realAttribute("/", "H_d") == settledH);
    CHECK(app::readSteadyTable(d / "w" / "steady.csv").points.at(0).H == Approx(settledH).epsilon(1e-6));
    // The layer flows from the first sample on (the dem run had 6 tau at theta): a warm start keeps velocities.
    CHECK(h5.dataset("/time_series/u").at(0) > 0.1);

    const auto seed = runGranflow("steady" + chute + " --set chute.seed=7 --set output.dir=" + (d / "x").string() + " --from " + newest.string());
    CHECK(seed.status == 2);
    CHECK_THAT(seed.output, Catch::Contains(newest.string()) && Catch::Contains("chute differs") && Catch::Contains("seed"));
    CHECK(isEmptyDir(d / "x"));
    const auto notCkpt = runGranflow("steady" + chute + " --set output.dir=" + (d / "x").string() + " --from " + (d / "d" / "dem.h5").string());
    CHECK(notCkpt.status == 2);
    CHECK_THAT(notCkpt.output, Catch::Contains("not a granflow checkpoint"));
    CHECK(isEmptyDir(d / "x"));
  }
}

namespace {

/// The bisection stopped after `stopAt` hook calls (samples within trials and trial ends), kept
/// through a checkpoint file, continued.
dem::HstopResult interruptedBisection(const Case& c, const dem::HstopSpec& spec, long stopAt, const fs::path& dir, bool* underway) {
  long calls = 0;
  try {
    dem::runHstop(c.chute, c.bed, c.settings, spec, {}, std::nullopt, {}, [&](const dem::DemEngine* e, const dem::HstopProgress& p) {
      if (++calls < stopAt) return;
      const app::RunRecord record("test", "");
      app::writeHstopCheckpoint(dir, c.bed, p, e, record);
      throw Interrupted{};
    });
    FAIL("the bisection ended before call " << stopAt);
  } catch (const Interrupted&) {
  }
  auto back = app::loadNewest<app::HstopCheckpoint>(dir, std::cerr, app::readHstopCheckpoint);
  REQUIRE(back.has_value());
  *underway = back->progress.underway;
  REQUIRE(back->bed.H == c.bed.H);
  return dem::runHstop(c.chute, back->bed, c.settings, spec, back->progress, back->underway);
}

}  // namespace

TEST_CASE("An h_stop bisection continued within or between trials equals the uninterrupted one", "[dem][protocols][checkpoint]") {
  TempDir d;
  Case c = spheres();
  dem::HstopSpec spec;
  spec.accelerateTau = 1.0;
  spec.thetaLowDeg = 12.0;
  spec.thetaHighDeg = 36.0;
  spec.resolutionDeg = 3.0;
  spec.observeTau = 10.0;
  spec.windowTau = 1.0;
  long calls = 0;
  std::vector<long> trialEnds;
  const dem::HstopResult whole = dem::runHstop(c.chute, c.bed, c.settings, spec, {}, std::nullopt, {},
                                               [&](const dem::DemEngine* e, const dem::HstopProgress&) {
                                                 ++calls;
                                                 if (!e) trialEnds.push_back(calls);
                                               });
  REQUIRE(whole.bracketed);
  REQUIRE(whole.trials.size() >= 4);
  REQUIRE(trialEnds.size() == whole.trials.size());
  // In the first trial's acceleration, at the end of the second trial, and late in the third trial at theta.
  const std::vector<std::pair<long, bool>> stops = {{2, true}, {trialEnds[1], false}, {trialEnds[2] - 2, true}};
  for (const auto& [stopAt, underwayExpected] : stops) {
    INFO("stopped at hook call " << stopAt << " of " << calls);
    bool underway = false;
    const auto resumed = interruptedBisection(c, spec, stopAt, d / ("h" + std::to_string(stopAt)), &underway);
    CHECK(underway == underwayExpected);
    REQUIRE(resumed.trials.size() == whole.trials.size());
    for (std::size_t k = 0; k < whole.trials.size(); ++k) {
      CHECK(resumed.trials[k].thetaDeg == whole.trials[k].thetaDeg);
      CHECK(resumed.trials[k].flowing == whole.trials[k].flowing);
      CHECK(resumed.trials[k].uWindow == whole.trials[k].uWindow);
      CHECK(resumed.trials[k].u == whole.trials[k].u);
      CHECK(resumed.trials[k].tau == whole.trials[k].tau);
    }
    CHECK(resumed.thetaStopDeg == whole.thetaStopDeg);
    CHECK(resumed.steps == whole.steps);
  }
}

TEST_CASE("granflow hstop --resume continues the trial under way, steady --from its bed equals a fresh steady run", "[cli][protocols][checkpoint]") {
  TempDir d;
  const std::string chute =
      " --set contact.preset=smoke --set chute.length_d=10 --set chute.width_d=4 --set chute.thickness_d=6"
      " --set chute.settle_max_tau=40 --set output.figures=false";
  const std::string hstop = "hstop" + chute + " --set hstop.theta_low_deg=12 --set hstop.theta_high_deg=36 --set hstop.resolution_deg=3"
                            " --set chute.checkpoint_interval_tau=2 --set output.dir=" + (d / "h").string();
  const auto first = runGranflow(hstop);
  INFO(first.output);
  REQUIRE(first.status == 0);
  const auto point = dataRows(d / "h" / "hstop.csv"), trials = dataRows(d / "h" / "hstop_trials.csv");
  const auto ckpts = app::checkpointsNewestFirst(d / "h" / "checkpoints");
  REQUIRE(ckpts.size() == 2);
  {
    // Steady from the h_stop bed and steady from its own pluviation start from the same bed.
    const std::string steady = "steady" + chute + " --set chute.theta_deg=26";
    const auto warm = runGranflow(steady + " --set output.dir=" + (d / "w").string() + " --from " + ckpts[0].string());
    const auto fresh = runGranflow(steady + " --set output.dir=" + (d / "f").string());
    INFO(warm.output);
    REQUIRE(warm.status == 0);
    REQUIRE(fresh.status == 0);
    CHECK_THAT(warm.output, Catch::Contains("its settled bed"));
    CHECK(dataRows(d / "w" / "steady_timeseries.csv") == dataRows(d / "f" / "steady_timeseries.csv"));
  }
  fs::copy(d / "h" / "checkpoints", d / "pristine");
  {
    // Tampered trials (an angle the bisection never chose, a flag of 0.5) are refused by name and
    // the older checkpoint used; with both tampered, nothing runs and nothing is removed.
    overwrite(ckpts[0], "/run/trials", 0, 13.0);
    const auto angle = runGranflow(hstop + " --resume");
    INFO(angle.output);
    CHECK(angle.status == 0);
    CHECK_THAT(angle.output, Catch::Contains("trial 1 at 13.000000 deg is not the bisection's next angle (12.000000 deg)") &&
                                 Catch::Contains("trying the previous one"));
    CHECK(dataRows(d / "h" / "hstop_trials.csv") == trials);
    fs::remove_all(d / "h" / "checkpoints");
    fs::copy(d / "pristine", d / "h" / "checkpoints");
    for (const auto& c : app::checkpointsNewestFirst(d / "h" / "checkpoints")) overwrite(c, "/run/trials", 1, 0.5);
    const auto flag = runGranflow(hstop + " --resume");
    CHECK(flag.status == 2);
    CHECK_THAT(flag.output, Catch::Contains("trial 1 has a flag that is neither 0 nor 1") && Catch::Contains("no usable checkpoint"));
    CHECK(app::checkpointsNewestFirst(d / "h" / "checkpoints").size() == 2);
    fs::remove_all(d / "h" / "checkpoints");
    fs::copy(d / "pristine", d / "h" / "checkpoints");
  }
  fs::remove(ckpts[0]);  // the newest follows the last trial; the one before is within it
  const auto r = runGranflow(hstop + " --resume");
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.output, Catch::Contains("resuming from " + ckpts[1].string()) && Catch::Contains("under way"));
  CHECK(dataRows(d / "h" / "hstop.csv") == point);
  CHECK(dataRows(d / "h" / "hstop_trials.csv") == trials);
  const auto dem = runGranflow("dem" + chute + " --set output.dir=" + (d / "h").string() + " --resume");
  CHECK(dem.status == 2);
  CHECK_THAT(dem.output, Catch::Contains("not of granflow dem"));
}

TEST_CASE("A steady run that stopped is still stopped, with the same series, when resumed from its last checkpoint", "[cli][protocols][checkpoint]") {
  TempDir d;
  const std::string steady =
      "steady --set contact.preset=smoke --set chute.length_d=10 --set chute.width_d=4 --set chute.thickness_d=6"
      " --set chute.settle_max_tau=40 --set output.figures=false --set chute.theta_deg=8 --set chute.checkpoint_interval_tau=0.5"
      " --set output.dir=" + (d / "s").string();
  const auto first = runGranflow(steady);
  INFO(first.output);
  REQUIRE(first.status == 0);
  REQUIRE_THAT(first.output, Catch::Contains("the flow stopped"));
  // The data rows agree; the header's run record (command line, wall time) may not.
  const std::string before = dataRows(d / "s" / "steady_timeseries.csv");
  const auto again = runGranflow(steady + " --resume");
  INFO(again.output);
  REQUIRE(again.status == 0);
  CHECK_THAT(again.output, Catch::Contains("the flow stopped"));
  CHECK(dataRows(d / "s" / "steady_timeseries.csv") == before);
}

TEST_CASE("A checkpoint's CPU cost counts each process at its own thread count, an older one at its record's threads", "[checkpoint]") {
  // Written before thread_s was recorded, by a 1-thread process (its record says so).
  const fs::path old = fs::path(GRANFLOW_SOURCE_DIR) /
                       "docs/validation/campaign_ar1/runs/steady_ar1.00_theta25.00_H20.00_seed1_warm/final/checkpoint_30366838.h5";
  const app::SteadyCheckpoint c = app::readSteadyCheckpoint(old);
  REQUIRE(c.progress.wallSeconds > 3000.0);
  CHECK(c.threadSeconds == c.progress.wallSeconds);

  // This process takes the run over, 0.2 s on 1 thread, then 0.3 s on 2 (as a campaign lends a
  // run an idle worker's core): 0.8 thread-seconds on top of the earlier processes'.
  const int saved = app::threadCount();
  app::setThreadCount(1);
  app::RunRecord record("test", c.scene);
  record.continueCost(c.threadSeconds);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  app::setThreadCount(2);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  TempDir d;
  const app::SteadyCheckpoint back = app::readSteadyCheckpoint(app::writeSteadyCheckpoint(d / "ckpt", c.state, c.progress, record, ""));
  const double mine = back.threadSeconds - c.threadSeconds;
#ifdef _OPENMP
  CHECK(mine >= 0.8);
  CHECK(mine < 0.8 + 2 * 0.2);  // (sleeps oversleep a little; 2 threads x 0.2 s of slack)
#else
  CHECK(mine >= 0.5);  // one thread whatever is asked
#endif
  app::setThreadCount(saved);
}
