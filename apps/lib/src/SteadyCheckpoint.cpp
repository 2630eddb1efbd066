#include "granflow/app/SteadyCheckpoint.hpp"

#include "granflow/app/DemCheckpoint.hpp"
#include "granflow/app/Hdf5File.hpp"
#include "granflow/app/InputError.hpp"
#include "granflow/app/RunRecord.hpp"

namespace granflow::app {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kErrorColumns = 6;

}  // namespace

fs::path writeSteadyCheckpoint(const fs::path& dir, const dem::EngineState& st, const dem::SteadyProgress& p, const RunRecord& record,
                               const std::string& warmStart, int keep) {
  return writeCheckpointFile(dir, st.steps, record, "steady", p.settledH, [&](Hdf5Writer& h5) {
    writeEngineState(h5, st);
    const dem::SteadyResult& r = p.result;
    writeRunAttributes(h5, {{"phase", static_cast<double>(p.phase)},
                            {"step_in_phase", static_cast<double>(p.stepInPhase)},
                            {"steps_at_start", static_cast<double>(p.stepsAtStart)},
                            {"settle_steps", static_cast<double>(p.settleSteps)},
                            {"t0_tau", p.t0},
                            {"first_at_theta", static_cast<double>(p.firstAtTheta)},
                            {"first_averaged", static_cast<double>(p.firstAveraged)},
                            {"wall_s", p.wallSeconds},
                            {"thread_s", record.threadSeconds()},
                            {"wall_at_steady_s", p.wallAtSteady},
                            {"next_error_mark", static_cast<double>(p.nextErrorMark)},
                            {"observations", static_cast<double>(p.observations)},
                            {"status", static_cast<double>(r.status)},
                            {"t_steady_tau", r.tSteady},
                            {"average_start_tau", r.averageStart},
                            {"profile_top_d", p.profileTop}});
    h5.attribute("/run", "warm_start", warmStart);
    h5.dataset("/run/series/t", r.t);
    h5.dataset("/run/series/u", r.useries);
    h5.dataset("/run/series/h", r.hseries);
    h5.dataset("/run/series/kinetic_energy", r.ke);
    std::vector<double> marks;
    for (const auto& e : r.errorVsTime) marks.insert(marks.end(), {e.averagedTau, e.wallSeconds, e.u, e.uErr, e.h, e.hErr});
    h5.dataset("/run/error_vs_time", marks, {r.errorVsTime.size(), kErrorColumns});
    h5.dataset("/run/profile_sums", p.profileSums);
    h5.dataset("/run/orientation/alpha_xz", p.orientations.alphaXz);
    h5.dataset("/run/orientation/alpha_xy", p.orientations.alphaXy);
  }, keep);
}

SteadyCheckpoint readSteadyCheckpoint(const fs::path& file) {
  CheckpointFile f = openCheckpoint(file);
  if (f.protocol != "steady")
    throw InputError(file.string() + ": a checkpoint of granflow " + f.protocol + ", not of granflow steady (to start a steady run "
                     "from its state, use granflow steady --from " + file.string() + ")");
  SteadyCheckpoint c;
  c.file = file;
  c.scene = std::move(f.scene);
  c.state = std::move(f.state);
  const Hdf5Reader h5(file);
  c.warmStart = h5.stringAttribute("/run", "warm_start");
  dem::SteadyProgress& p = c.progress;
  dem::SteadyResult& r = p.result;
  p.phase = static_cast<dem::SteadyPhase>(runCount(h5, "phase", 0, 2));
  p.stepInPhase = runCount(h5, "step_in_phase", 0, 1e17);
  p.settledH = f.settledH;
  p.stepsAtStart = runCount(h5, "steps_at_start", 0, 1e17);
  p.settleSteps = runCount(h5, "settle_steps", 0, 1e17);
  p.t0 = runAttribute(h5, "t0_tau");
  p.firstAtTheta = static_cast<std::size_t>(runCount(h5, "first_at_theta", 0, 1e15));
  p.firstAveraged = static_cast<std::size_t>(runCount(h5, "first_averaged", 0, 1e15));
  p.wallSeconds = runAttribute(h5, "wall_s");
  c.threadSeconds = runThreadSeconds(h5, p.wallSeconds);
  p.wallAtSteady = runAttribute(h5, "wall_at_steady_s");
  p.nextErrorMark = static_cast<int>(runCount(h5, "next_error_mark", 0, 1000));
  p.observations = runCount(h5, "observations", 0, 1e17);
  r.status = static_cast<dem::SteadyStatus>(runCount(h5, "status", 0, 2));
  r.tSteady = runAttribute(h5, "t_steady_tau");
  r.averageStart = runAttribute(h5, "average_start_tau");
  p.profileTop = runAttribute(h5, "profile_top_d");
  r.t = h5.dataset("/run/series/t");
  r.useries = h5.dataset("/run/series/u");
  r.hseries = h5.dataset("/run/series/h");
  r.ke = h5.dataset("/run/series/kinetic_energy");
  const std::size_t n = r.t.size();
  if (r.useries.size() != n || r.hseries.size() != n || r.ke.size() != n) throw InputError(file.string() + ": time series of different lengths");
  if (p.firstAtTheta > n || p.firstAveraged > n) throw InputError(file.string() + ": series indices beyond the series");
  const auto marks = h5.dataset("/run/error_vs_time");
  if (marks.size() % kErrorColumns != 0) throw InputError(file.string() + ": error marks of the wrong shape");
  for (std::size_t k = 0; k < marks.size(); k += kErrorColumns)
    r.errorVsTime.push_back({marks[k], marks[k + 1], marks[k + 2], marks[k + 3], marks[k + 4], marks[k + 5]});
  p.profileSums = h5.dataset("/run/profile_sums");
  p.orientations.alphaXz = h5.dataset("/run/orientation/alpha_xz");
  p.orientations.alphaXy = h5.dataset("/run/orientation/alpha_xy");
  if (p.orientations.alphaXz.size() != p.orientations.alphaXy.size())
    throw InputError(file.string() + ": orientation samples of different lengths");
  return c;
}

}  // namespace granflow::app
