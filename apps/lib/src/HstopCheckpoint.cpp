#include "granflow/app/HstopCheckpoint.hpp"

#include <cmath>

#include "granflow/app/DemCheckpoint.hpp"
#include "granflow/app/Hdf5File.hpp"
#include "granflow/app/InputError.hpp"
#include "granflow/app/RunRecord.hpp"

namespace granflow::app {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kTrialColumns = 9;  // /run/trials

/// The bed in the engine-state layout: its particles and bodies exactly, no contacts yet.
dem::EngineState bedState(const dem::SettledBed& bed) {
  dem::EngineState st;
  st.particles = bed.particles;
  st.bodies = bed.bodies;
  st.listX0 = bed.particles.x;
  st.listY0 = bed.particles.y;
  st.listZ0 = bed.particles.z;
  st.wallXi.assign(bed.particles.size(), {0.0, 0.0, 0.0});
  st.time = bed.tau;
  return st;
}

}  // namespace

fs::path writeHstopCheckpoint(const fs::path& dir, const dem::SettledBed& bed, const dem::HstopProgress& p, const dem::DemEngine* underway,
                              const RunRecord& record, int keep) {
  const long steps = p.steps + (underway ? underway->steps() : 0);
  return writeCheckpointFile(dir, steps, record, "hstop", bed.H, [&](Hdf5Writer& h5) {
    writeEngineState(h5, bedState(bed), "/bed");
    if (underway) writeEngineState(h5, underway->state());
    writeRunAttributes(h5, {{"bed_settling_tau", bed.tau},
                            {"bed_at_rest", bed.atRest ? 1.0 : 0.0},
                            {"steps_of_finished_trials", static_cast<double>(p.steps)},
                            {"trial_underway", p.underway ? 1.0 : 0.0},
                            {"trial_phase", static_cast<double>(p.phase)},
                            {"step_in_phase", static_cast<double>(p.stepInPhase)},
                            {"trial_theta_deg", p.thetaDeg},
                            {"trial_t0_tau", p.t0},
                            {"wall_s", p.wallSeconds},
                            {"thread_s", record.threadSeconds()}});
    std::vector<double> trials;
    for (const auto& t : p.trials)
      trials.insert(trials.end(), {t.thetaDeg, t.flowing ? 1.0 : 0.0, t.stillDecelerating ? 1.0 : 0.0, t.kePerParticle, t.uWindow, t.u, t.h, t.tau,
                                     t.creeping ? 1.0 : 0.0});
    h5.dataset("/run/trials", trials, {p.trials.size(), kTrialColumns});
    h5.dataset("/run/trial_series/t", p.t);
    h5.dataset("/run/trial_series/u", p.u);
    h5.dataset("/run/trial_series/kinetic_energy", p.ke);
  }, keep);
}

HstopCheckpoint readHstopCheckpoint(const fs::path& file) {
  CheckpointFile f = openCheckpoint(file);
  if (f.protocol != "hstop")
    throw InputError(file.string() + ": a checkpoint of granflow " + f.protocol + ", not of granflow hstop");
  HstopCheckpoint c;
  c.file = file;
  c.scene = std::move(f.scene);
  const Hdf5Reader h5(file);
  c.bed.particles = std::move(f.state.particles);
  c.bed.bodies = std::move(f.state.bodies);
  c.bed.H = f.settledH;
  c.bed.tau = runAttribute(h5, "bed_settling_tau");
  c.bed.atRest = runCount(h5, "bed_at_rest", 0, 1) != 0;
  dem::HstopProgress& p = c.progress;
  p.steps = runCount(h5, "steps_of_finished_trials", 0, 1e17);
  p.underway = runCount(h5, "trial_underway", 0, 1) != 0;
  p.phase = static_cast<int>(runCount(h5, "trial_phase", 0, 1));
  p.stepInPhase = runCount(h5, "step_in_phase", 0, 1e17);
  p.thetaDeg = runAttribute(h5, "trial_theta_deg");
  p.t0 = runAttribute(h5, "trial_t0_tau");
  p.wallSeconds = runAttribute(h5, "wall_s");
  c.threadSeconds = runThreadSeconds(h5, p.wallSeconds);
  const auto trials = h5.dataset("/run/trials");
  if (trials.size() % kTrialColumns != 0) throw InputError(file.string() + ": trials of the wrong shape");
  for (std::size_t k = 0; k < trials.size(); k += kTrialColumns) {
    const auto damaged = [&](const char* what) {
      return InputError(file.string() + ": trial " + std::to_string(k / kTrialColumns + 1) + " " + what);
    };
    for (std::size_t j = 0; j < kTrialColumns; ++j)
      if (!std::isfinite(trials[k + j])) throw damaged("holds a non-finite value");
    for (const std::size_t j : {1, 2, 8})  // flowing, still_decelerating, creeping
      if (trials[k + j] != 0.0 && trials[k + j] != 1.0) throw damaged("has a flag that is neither 0 nor 1");
    if (trials[k + 7] < 0.0) throw damaged("has a negative time at theta");
    dem::HstopTrial t;
    t.thetaDeg = trials[k];
    t.flowing = trials[k + 1] != 0.0;
    t.stillDecelerating = trials[k + 2] != 0.0;
    t.kePerParticle = trials[k + 3];
    t.uWindow = trials[k + 4];
    t.u = trials[k + 5];
    t.h = trials[k + 6];
    t.tau = trials[k + 7];
    t.creeping = trials[k + 8] != 0.0;
    p.trials.push_back(t);
  }
  p.t = h5.dataset("/run/trial_series/t");
  p.u = h5.dataset("/run/trial_series/u");
  p.ke = h5.dataset("/run/trial_series/kinetic_energy");
  if (p.u.size() != p.t.size() || p.ke.size() != p.t.size()) throw InputError(file.string() + ": trial series of different lengths");
  if (p.underway) {
    if (!h5.exists("/engine")) throw InputError(file.string() + ": a trial under way without its engine state");
    c.underway = readEngineState(h5);
  }
  return c;
}

void checkHstopBisection(const HstopCheckpoint& c, const dem::HstopSpec& spec) {
  const auto& trials = c.progress.trials;
  std::vector<dem::HstopTrial> before;
  for (std::size_t k = 0; k < trials.size(); ++k) {
    const auto next = dem::nextHstopTheta(spec, before);
    if (!next || *next != trials[k].thetaDeg)
      throw InputError(c.file.string() + ": trial " + std::to_string(k + 1) + " at " + std::to_string(trials[k].thetaDeg) +
                       " deg is not the bisection's " + (next ? "next angle (" + std::to_string(*next) + " deg)" : "(it had ended)"));
    before.push_back(trials[k]);
  }
  if (c.progress.underway) {
    const auto next = dem::nextHstopTheta(spec, before);
    if (!next || *next != c.progress.thetaDeg)
      throw InputError(c.file.string() + ": the trial under way at " + std::to_string(c.progress.thetaDeg) +
                       " deg is not the bisection's next");
  }
}

}  // namespace granflow::app
