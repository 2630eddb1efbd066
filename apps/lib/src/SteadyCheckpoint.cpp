#include "granflow/app/SteadyCheckpoint.hpp"

#include "granflow/app/DemCheckpoint.hpp"
#include "granflow/app/Hdf5File.hpp"
#include "granflow/app/InputError.hpp"
#include "granflow/app/RunRecord.hpp"

namespace granflow::app {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kScalars = 15;  // /run/progress: see writeSteadyCheckpoint
constexpr std::size_t kErrorColumns = 6;

}  // namespace

fs::path writeSteadyCheckpoint(const fs::path& dir, const dem::EngineState& st, const dem::SteadyProgress& p, const RunRecord& record,
                               const std::string& warmStart, int keep) {
  return writeCheckpointFile(dir, st.steps, record, "steady", [&](Hdf5Writer& h5) {
    writeEngineState(h5, st);
    const dem::SteadyResult& r = p.result;
    h5.dataset("/run/progress", {static_cast<double>(p.phase), static_cast<double>(p.stepInPhase), p.settledH,
                                 static_cast<double>(p.stepsAtStart), p.t0, static_cast<double>(p.firstAtTheta),
                                 static_cast<double>(p.firstAveraged), p.wallSeconds, p.wallAtSteady,
                                 static_cast<double>(p.nextErrorMark), static_cast<double>(p.observations),
                                 static_cast<double>(r.status), r.tSteady, r.averageStart, p.profileTop});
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
  const auto v = h5.dataset("/run/progress");
  if (v.size() != kScalars) throw InputError(file.string() + ": steady progress of the wrong length");
  dem::SteadyProgress& p = c.progress;
  dem::SteadyResult& r = p.result;
  if (!(v[0] >= 0 && v[0] <= 2)) throw InputError(file.string() + ": unknown steady phase");
  if (!(v[11] >= 0 && v[11] <= 2)) throw InputError(file.string() + ": unknown steady status");
  p.phase = static_cast<dem::SteadyPhase>(static_cast<int>(v[0]));
  p.stepInPhase = static_cast<long>(v[1]);
  p.settledH = v[2];
  p.stepsAtStart = static_cast<long>(v[3]);
  p.t0 = v[4];
  p.firstAtTheta = static_cast<std::size_t>(v[5]);
  p.firstAveraged = static_cast<std::size_t>(v[6]);
  p.wallSeconds = v[7];
  p.wallAtSteady = v[8];
  p.nextErrorMark = static_cast<int>(v[9]);
  p.observations = static_cast<long>(v[10]);
  r.status = static_cast<dem::SteadyStatus>(static_cast<int>(v[11]));
  r.tSteady = v[12];
  r.averageStart = v[13];
  p.profileTop = v[14];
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
