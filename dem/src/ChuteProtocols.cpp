#include "granflow/dem/ChuteProtocols.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "PhaseRunner.hpp"
#include "granflow/dem/SteadyStateTest.hpp"

namespace granflow::dem {
namespace {

// A steady run has stopped when its mean velocity, averaged over this window, is below stoppedU.
constexpr double kStoppedWindowTau = 5.0;

}  // namespace

SettledBed pluviate(const Chute& chute, const DemSettings& settings, double maxTau, double restKe, const ProgressHook& hook) {
  DemSettings s = settings;
  s.gravity = tiltedGravity(0.0);
  auto engine = startEngine(chute.particles, chute.bodies, s);
  DemEngine& e = *engine;
  int quiet = 0;
  SettledBed bed;
  runFor(chute, e, maxTau, phaseSteps(kRestCheckTau, s.dt), "pluviation", hook, [&] {
    quiet = kePerParticle(e, chute) < restKe ? quiet + 1 : 0;  // restTest() with this threshold
    return quiet < kRestChecks;
  });
  bed.atRest = quiet >= kRestChecks;
  // In the chute's order: every engine built from a bed renumbers it alike.
  auto [particles, bodies] = e.inOriginalOrder();
  bed.particles = std::move(particles);
  // Start the next phase from rest: what is left is the settling's residual jiggle.
  for (auto* v : {&bed.particles.vx, &bed.particles.vy, &bed.particles.vz, &bed.particles.wx, &bed.particles.wy, &bed.particles.wz})
    std::fill(v->begin(), v->end(), 0.0);
  if (bodies) {
    bed.bodies = std::move(bodies);
    for (auto* v : {&bed.bodies->vx, &bed.bodies->vy, &bed.bodies->vz}) std::fill(v->begin(), v->end(), 0.0);
    std::fill(bed.bodies->L.begin(), bed.bodies->L.end(), Vector3{0.0, 0.0, 0.0});
  }
  bed.H = layerThickness(chute, e);
  bed.tau = e.time();
  return bed;
}

namespace {

// Runs the trial under way in p on e (built for its phase) to its decision: accelerate, then
// theta until stopped, flowing, or observeTau.
HstopTrial runTrial(const Chute& chute, DemEngine& e, const HstopSpec& spec, HstopProgress& p, const ProgressHook& hook,
                    const HstopSampleHook& onSample, const std::function<double()>& wall) {
  const long every = phaseSteps(0.25, e.settings().dt);
  auto runPhase = [&](double tau, const char* name, auto each) {
    runPhaseFrom(chute, e, p.stepInPhase, tau, every, name, hook, each, [&] {
      p.wallSeconds = wall();
      if (onSample) onSample(&e, p);
    });
  };
  if (p.phase == 0) {
    if (spec.accelerateTau > 0.0) runPhase(spec.accelerateTau, "acceleration", [] { return true; });
    e.setGravity(tiltedGravity(p.thetaDeg));
    p.phase = 1;
    p.stepInPhase = 0;
    p.t0 = e.time();
  }
  HstopTrial trial;
  trial.thetaDeg = p.thetaDeg;
  // A trial resumed after its decision's sample (the hook saw it) decides again on the same series.
  TrialVerdict verdict = TrialVerdict::Undecided;
  auto decide = [&] {
    verdict = classifyTrial(p.t, p.u, layerThickness(chute, e), spec);
    return verdict != TrialVerdict::Undecided;
  };
  if (!decide())
    runPhase(spec.observeTau, "theta", [&] {
      p.t.push_back(e.time() - p.t0);
      p.u.push_back(meanVelocity(chute, e));
      p.ke.push_back(kePerParticle(e, chute));
      return !decide();
    });
  trial.kePerParticle = trailingMean(p.t, p.ke, spec.windowTau);
  trial.uWindow = trailingMean(p.t, p.u, spec.windowTau);
  const bool decided = verdict != TrialVerdict::Undecided;
  trial.flowing = decided ? verdict == TrialVerdict::Flowing : !(std::fabs(trial.uWindow) < spec.stoppedU);
  trial.creeping = verdict == TrialVerdict::Creeping;
  trial.stillDecelerating = !decided && trial.flowing;
  trial.u = meanVelocity(chute, e);
  trial.h = layerThickness(chute, e);
  trial.tau = e.time() - p.t0;
  return trial;
}

}  // namespace

double trailingMean(const std::vector<double>& t, const std::vector<double>& v, double window) {
  double sum = 0.0;
  int n = 0;
  for (std::size_t k = t.size(); k-- > 0 && t[k] >= t.back() - window;) { sum += v[k]; ++n; }
  return n ? sum / n : 0.0;
}

TrialVerdict classifyTrial(const std::vector<double>& t, const std::vector<double>& u, double h, const HstopSpec& spec) {
  if (t.empty() || t.back() < spec.windowTau) return TrialVerdict::Undecided;
  const double mean = trailingMean(t, u, spec.windowTau);
  // Stopped: the mean velocity over a full window is below the threshold (the bed may still
  // rattle, but it no longer flows; it cannot restart below its start angle).
  if (std::fabs(mean) < spec.stoppedU) return TrialVerdict::Stopped;
  if (t.back() < 2.0 * spec.windowTau) return TrialVerdict::Undecided;
  // Creeping: still moving, but far slower than any steady flow of the flow rule (g = d = 1).
  if (spec.creepFroude > 0.0 && mean < spec.creepFroude * std::sqrt(std::max(h, 0.0))) return TrialVerdict::Creeping;
  // Flowing: clearly above the threshold (10x) and no longer falling (steady or accelerating).
  // A layer still decelerating is watched until observeTau.
  if (mean > 10.0 * spec.stoppedU) {
    const TrendEstimate trend = trailingTrend(t, u, spec.windowTau);
    if (trend.change >= -spec.decelerationTolerance * trend.mean) return TrialVerdict::Flowing;
  }
  return TrialVerdict::Undecided;
}

HstopTrial classifyAt(const Chute& chute, const SettledBed& bed, const DemSettings& settings, const HstopSpec& spec,
                      double thetaDeg, long* steps, const ProgressHook& hook) {
  DemSettings s = settings;
  s.gravity = tiltedGravity(spec.accelerateAngleDeg);
  auto engine = startEngine(bed.particles, bed.bodies, s);
  HstopProgress p;
  p.underway = true;
  p.thetaDeg = thetaDeg;
  const HstopTrial trial = runTrial(chute, *engine, spec, p, hook, {}, [] { return 0.0; });
  if (steps) *steps += engine->steps();
  return trial;
}

std::optional<double> nextHstopTheta(const HstopSpec& spec, const std::vector<HstopTrial>& trials) {
  if (trials.empty()) return spec.thetaLowDeg;
  if (trials.size() == 1) return spec.thetaHighDeg;
  if (trials[0].flowing || !trials[1].flowing) return std::nullopt;  // not bracketed
  double lo = spec.thetaLowDeg, hi = spec.thetaHighDeg;
  for (std::size_t k = 2; k < trials.size(); ++k) (trials[k].flowing ? hi : lo) = 0.5 * (lo + hi);
  if (hi - lo > spec.resolutionDeg) return 0.5 * (lo + hi);
  return std::nullopt;
}

HstopResult runHstop(const Chute& chute, const SettledBed& bed, const DemSettings& settings, const HstopSpec& spec,
                     const ProgressHook& hook) {
  return runHstop(chute, bed, settings, spec, HstopProgress{}, std::nullopt, hook);
}

HstopResult runHstop(const Chute& chute, const SettledBed& bed, const DemSettings& settings, const HstopSpec& spec,
                     HstopProgress p, const std::optional<EngineState>& underwayState, const ProgressHook& hook,
                     const HstopSampleHook& onSample) {
  const auto start = std::chrono::steady_clock::now();
  const double wallBefore = p.wallSeconds;
  const std::function<double()> wall = [&] {
    return wallBefore + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  while (const auto theta = nextHstopTheta(spec, p.trials)) {
    // Phases named "trial N at theta: acceleration" / "...: theta".
    ProgressHook named;
    if (hook) {
      std::ostringstream label;
      label << "trial " << p.trials.size() + 1 << " at " << *theta << " deg: ";
      named = [&hook, prefix = label.str()](const PhaseReport& r) {
        const std::string phase = prefix + r.phase;
        hook(PhaseReport{phase, r.t, r.tEnd, r.u, r.h, r.kePerParticle});
      };
    }
    DemSettings s = settings;
    std::unique_ptr<DemEngine> engine;
    if (p.underway) {
      if (!underwayState) throw DemError("h_stop: the trial under way has no saved engine state");
      if (p.thetaDeg != *theta)
        throw DemError("h_stop: the trial under way (theta = " + std::to_string(p.thetaDeg) + " deg) is not the bisection's next (" +
                       std::to_string(*theta) + " deg)");
      s.gravity = hstopGravity(spec, p);
      engine = std::make_unique<DemEngine>(*underwayState, s);
    } else {
      p.underway = true;
      p.thetaDeg = *theta;
      p.phase = 0;
      p.stepInPhase = 0;
      s.gravity = tiltedGravity(spec.accelerateAngleDeg);
      engine = startEngine(bed.particles, bed.bodies, s);
    }
    const HstopTrial trial = runTrial(chute, *engine, spec, p, named, onSample, wall);
    p.trials.push_back(trial);
    p.steps += engine->steps();
    p.underway = false;
    p.t.clear();
    p.u.clear();
    p.ke.clear();
    p.wallSeconds = wall();
    if (onSample) onSample(nullptr, p);
  }
  HstopResult r;
  r.H = bed.H;
  r.trials = p.trials;
  r.steps = p.steps;
  r.wallSeconds = wall();
  r.bracketed = r.trials.size() >= 2 && !r.trials[0].flowing && r.trials[1].flowing;
  if (!r.bracketed) return r;
  double lo = spec.thetaLowDeg, hi = spec.thetaHighDeg;
  for (std::size_t k = 2; k < r.trials.size(); ++k) (r.trials[k].flowing ? hi : lo) = r.trials[k].thetaDeg;
  r.largestStoppingDeg = lo;
  r.smallestFlowingDeg = hi;
  r.thetaStopDeg = 0.5 * (lo + hi);
  r.thetaStopErr = 0.5 * (hi - lo);
  return r;
}

SteadyProgress startSteady(const SteadySpec& spec, double settledH, long engineSteps) {
  SteadyProgress p;
  p.phase = spec.accelerate && spec.accelerateTau > 0.0 ? SteadyPhase::Acceleration : SteadyPhase::Approach;
  p.settledH = settledH;
  p.stepsAtStart = engineSteps;
  return p;
}

SteadyResult runSteady(const Chute& chute, const SettledBed& bed, const DemSettings& settings, const SteadySpec& spec,
                       const ProgressHook& hook) {
  const SteadyProgress start = startSteady(spec, bed.H, 0);
  DemSettings s = settings;
  s.gravity = steadyGravity(spec, start);
  auto engine = startEngine(bed.particles, bed.bodies, s);
  return runSteady(chute, *engine, spec, start, hook);
}

std::array<double, 3> hstopGravity(const HstopSpec& spec, const HstopProgress& progress) {
  return tiltedGravity(progress.phase == 0 ? spec.accelerateAngleDeg : progress.thetaDeg);
}

std::array<double, 3> steadyGravity(const SteadySpec& spec, const SteadyProgress& progress) {
  return tiltedGravity(progress.phase == SteadyPhase::Acceleration ? spec.accelerateAngleDeg : spec.thetaDeg);
}

SteadyResult runSteady(const Chute& chute, DemEngine& e, const SteadySpec& spec, SteadyProgress p, const ProgressHook& hook,
                       const SteadySampleHook& onSample) {
  return continueSteady(chute, e, spec, p, hook, onSample);
}

SteadyResult continueSteady(const Chute& chute, DemEngine& e, const SteadySpec& spec, SteadyProgress& p, const ProgressHook& hook,
                            const SteadySampleHook& onSample) {
  const auto start = std::chrono::steady_clock::now();
  const double wallBefore = p.wallSeconds;
  auto wall = [&] { return wallBefore + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  SteadyResult& r = p.result;
  const double dt = e.settings().dt;
  const long every = phaseSteps(spec.sampleIntervalTau, dt);
  auto record = [&](double t) {
    r.t.push_back(t);
    r.useries.push_back(meanVelocity(chute, e));
    r.hseries.push_back(layerThickness(chute, e));
    r.ke.push_back(kePerParticle(e, chute));
  };
  // The current phase on from p.stepInPhase; the sample hook sees each sample.
  auto runPhase = [&](double tau, const char* name, auto each) {
    runPhaseFrom(chute, e, p.stepInPhase, tau, every, name, hook, each, [&] {
      p.wallSeconds = wall();
      if (onSample) onSample(e, p);
    });
  };
  auto enter = [&](SteadyPhase phase) {
    p.phase = phase;
    p.stepInPhase = 0;
  };
  auto atTheta = [&](const std::vector<double>& v) { return std::vector<double>(v.begin() + static_cast<long>(p.firstAtTheta), v.end()); };

  if (p.phase == SteadyPhase::Acceleration) {
    e.setGravity(tiltedGravity(spec.accelerateAngleDeg));
    runPhase(spec.accelerateTau, "acceleration", [&] {
      record(static_cast<double>(p.stepInPhase) * dt - spec.accelerateTau);
      return true;
    });
    enter(SteadyPhase::Approach);
  }
  e.setGravity(tiltedGravity(spec.thetaDeg));
  if (p.phase == SteadyPhase::Approach) {
    if (p.stepInPhase == 0) {
      p.t0 = e.time();
      p.firstAtTheta = r.t.size();
    }
    // (A run saved after the sample that found it stopped is not run on.)
    if (r.status != SteadyStatus::Stopped) runPhase(spec.maxTau, "approach", [&] {
      const double t = e.time() - p.t0;
      record(t);
      // Stopped: the mean velocity over the last kStoppedWindowTau (or the trend window, if
      // shorter) is below the threshold. Checked before the steady test: a bed at rest is steady
      // too, but it is not a steady flow.
      const double stopWindow = std::min(kStoppedWindowTau, spec.trendWindowTau);
      if (t >= stopWindow) {
        double um = 0.0;
        int n = 0;
        for (std::size_t k = r.t.size(); k-- > p.firstAtTheta && r.t[k] >= t - stopWindow;) { um += r.useries[k]; ++n; }
        if (n && std::fabs(um / n) < spec.stoppedU) {
          r.status = SteadyStatus::Stopped;
          return false;
        }
      }
      if (t < spec.trendWindowTau) return true;
      const auto tt = atTheta(r.t);
      if (isSteady(trailingTrend(tt, atTheta(r.useries), spec.trendWindowTau), spec.tolerance) &&
          isSteady(trailingTrend(tt, atTheta(r.hseries), spec.trendWindowTau), spec.tolerance)) {
        r.status = SteadyStatus::Steady;
        r.tSteady = t;
        // The averaging window starts here; its layers reach well above the surface.
        r.averageStart = t;
        p.firstAveraged = r.t.size();
        p.wallAtSteady = wall();
        p.profileTop = 1.5 * std::max(p.settledH, r.hseries.back()) + 4.0;
        enter(SteadyPhase::Average);
        return false;
      }
      return true;
    });
    if (p.phase != SteadyPhase::Average) {
      if (r.status != SteadyStatus::Stopped) r.status = SteadyStatus::NotSteady;
      r.steps = e.steps() - p.stepsAtStart;
      r.wallSeconds = wall();
      return r;
    }
  }
  // Averaging window.
  std::optional<LayerProfiles> profiles;
  const bool orient = spec.orientation && e.bodies();
  const ProfileSpec& observe = spec.profiles ? *spec.profiles : spec.observation;
  long observeEvery = 0;
  if (spec.profiles) {
    e.setRecordContactForces(true);
    profiles.emplace(spec.profiles->layerD, p.profileTop, chute.box.Lx, chute.box.Ly, chute.baseCount);
    if (!p.profileSums.empty()) profiles->restoreSums(p.profileSums);
  }
  if (spec.profiles || orient) observeEvery = std::max(1L, phaseSteps(observe.intervalTau, dt) / every);
  auto window = [&](const std::vector<double>& v) { return std::vector<double>(v.begin() + static_cast<long>(p.firstAveraged), v.end()); };
  const int marks = 8;
  runPhase(spec.averageTau, "average", [&] {
    const double t = e.time() - p.t0;
    record(t);
    if (observeEvery > 0 && ++p.observations % observeEvery == 0) {
      if (profiles) {
        profiles->sample(e);
        p.profileSums = profiles->sums();
      }
      // Orientation of the rods outside the excluded zones (the h of this snapshot).
      if (orient) p.orientations.sample(e, observe.excludeD, r.hseries.back() - observe.excludeD);
    }
    if (t - r.averageStart >= spec.averageTau * p.nextErrorMark / marks - 1e-9) {
      const BlockEstimate bu = blockAverage(window(r.useries)), bh = blockAverage(window(r.hseries));
      r.errorVsTime.push_back({t - r.averageStart, wall() - p.wallAtSteady, bu.mean, bu.stdError, bh.mean, bh.stdError});
      ++p.nextErrorMark;
    }
    return true;
  });
  const auto ta = window(r.t), u = window(r.useries), h = window(r.hseries);
  if (p.nextErrorMark <= marks && !u.empty()) {  // the window's end fell just short of the last mark
    const BlockEstimate bu = blockAverage(u), bh = blockAverage(h);
    r.errorVsTime.push_back({ta.back() - r.averageStart, wall() - p.wallAtSteady, bu.mean, bu.stdError, bh.mean, bh.stdError});
  }
  r.averageEnd = e.time() - p.t0;
  r.u = blockAverage(u);
  r.h = blockAverage(h);
  const auto trend = trailingTrend(ta, u, spec.averageTau);
  r.uChangeInWindow = r.u.mean != 0.0 ? trend.change / r.u.mean : 0.0;
  if (r.h.mean > 0.0) {
    r.froude = r.u.mean / std::sqrt(r.h.mean);  // u in sqrt(g d), h in d
    const double ru = r.u.mean != 0.0 ? r.u.stdError / r.u.mean : 0.0, rh = 0.5 * r.h.stdError / r.h.mean;
    r.froudeErr = std::fabs(r.froude) * std::sqrt(ru * ru + rh * rh);
  }
  if (profiles) r.profile = profiles->result(r.h.mean, spec.profiles->excludeD);
  if (orient) r.orientation = summarize(p.orientations);
  r.steps = e.steps() - p.stepsAtStart;
  r.wallSeconds = wall();
  return r;
}

}  // namespace granflow::dem
