#include "granflow/app/DemCheckpoint.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>

#include "granflow/app/Hdf5File.hpp"
#include "granflow/app/InputError.hpp"
#include "granflow/app/RunRecord.hpp"
#include "granflow/app/Scene.hpp"

namespace granflow::app {
namespace {

namespace fs = std::filesystem;
using Field = std::vector<double> dem::Particles::*;

// Every per-particle array of the engine's state, by name.
const std::pair<const char*, Field> kParticleFields[] = {
    {"x", &dem::Particles::x},           {"y", &dem::Particles::y},           {"z", &dem::Particles::z},
    {"vx", &dem::Particles::vx},         {"vy", &dem::Particles::vy},         {"vz", &dem::Particles::vz},
    {"wx", &dem::Particles::wx},         {"wy", &dem::Particles::wy},         {"wz", &dem::Particles::wz},
    {"fx", &dem::Particles::fx},         {"fy", &dem::Particles::fy},         {"fz", &dem::Particles::fz},
    {"tx", &dem::Particles::tx},         {"ty", &dem::Particles::ty},         {"tz", &dem::Particles::tz},
    {"radius", &dem::Particles::radius}, {"mass", &dem::Particles::mass},     {"inv_mass", &dem::Particles::invMass},
    {"inv_inertia", &dem::Particles::invInertia}};

bool finite(const double* v, std::size_t n) {
  for (std::size_t k = 0; k < n; ++k)
    if (!std::isfinite(v[k])) return false;
  return true;
}

// Every particle field finite and in range, before anything touches the engine: a damaged state
// would run to garbage (or past the end of an array) instead of failing.
void checkEngineState(const dem::EngineState& st, const fs::path& file) {
  const dem::Particles& p = st.particles;
  const std::size_t n = p.size();
  for (const auto& [name, field] : kParticleFields)
    if (!finite((p.*field).data(), n)) throw InputError(file.string() + ": particle array " + std::string(name) + " holds a value that is not finite");
  for (std::size_t i = 0; i < n; ++i) {
    const bool inBody = !p.body.empty() && p.body[i] >= 0;
    const bool ok = p.radius[i] > 0.0 && p.radius[i] <= 1e3 && p.mass[i] > 0.0 && p.invMass[i] >= 0.0 && p.invInertia[i] >= 0.0 &&
                    // a free sphere: 1/m, or 0 when fixed; a rod's sphere carries its body's 1/m
                    (inBody || p.invMass[i] == 0.0 || std::fabs(p.invMass[i] * p.mass[i] - 1.0) <= 1e-9);
    if (!ok)
      throw InputError(file.string() + ": particle " + std::to_string(i) + ": radius, mass or inverse mass out of range (radius " +
                       std::to_string(p.radius[i]) + ", mass " + std::to_string(p.mass[i]) + ", 1/m " + std::to_string(p.invMass[i]) + ")");
  }
  if (st.bodies) {
    const std::size_t nb = st.bodies->size();
    for (std::size_t i = 0; i < p.body.size(); ++i)
      if (p.body[i] >= static_cast<std::int32_t>(nb))
        throw InputError(file.string() + ": particle " + std::to_string(i) + " belongs to body " + std::to_string(p.body[i]) + " of " + std::to_string(nb));
  } else {
    for (std::int32_t b : p.body)
      if (b >= 0) throw InputError(file.string() + ": a particle belongs to a body, but the checkpoint has no bodies");
  }
  for (const auto* v : {&st.listX0, &st.listY0, &st.listZ0})
    if (!finite(v->data(), v->size())) throw InputError(file.string() + ": the Verlet reference positions are not finite");
  for (const auto& w : st.wallXi)
    if (!finite(w.data(), 3)) throw InputError(file.string() + ": a wall spring is not finite");
}

std::vector<double> flatten(const std::vector<std::array<double, 3>>& v) {
  std::vector<double> out;
  out.reserve(3 * v.size());
  for (const auto& a : v) out.insert(out.end(), a.begin(), a.end());
  return out;
}

template <std::size_t K>
std::vector<double> flat(const std::vector<std::array<double, K>>& v) {
  std::vector<double> out;
  for (const auto& a : v) out.insert(out.end(), a.begin(), a.end());
  return out;
}

template <std::size_t K>
std::vector<std::array<double, K>> unflat(const std::vector<double>& v, std::size_t n, const fs::path& file, const char* what) {
  if (v.size() != K * n) throw InputError(file.string() + ": " + what + " of the wrong shape");
  std::vector<std::array<double, K>> out(n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < K; ++k) out[i][k] = v[K * i + k];
  return out;
}

void writeBodies(Hdf5Writer& h5, const dem::Bodies& b, const std::string& root) {
  const std::size_t n = b.size();
  const std::pair<const char*, const std::vector<double>*> scalars[] = {
      {"x", &b.x}, {"y", &b.y}, {"z", &b.z}, {"vx", &b.vx}, {"vy", &b.vy}, {"vz", &b.vz},
      {"fx", &b.fx}, {"fy", &b.fy}, {"fz", &b.fz}, {"mass", &b.mass}, {"inv_mass", &b.invMass}};
  for (const auto& [name, v] : scalars) h5.dataset((root + "/bodies/") + name, *v);
  h5.dataset(root + "/bodies/q", flat(b.q), {n, 4});
  h5.dataset(root + "/bodies/L", flat(b.L), {n, 3});
  h5.dataset(root + "/bodies/torque", flat(b.torque), {n, 3});
  h5.dataset(root + "/bodies/inertia", flat(b.inertia), {n, 3});
  h5.dataset(root + "/bodies/offset", flat(b.offset), {b.offset.size(), 3});
  h5.dataset(root + "/bodies/first", std::vector<double>(b.first.begin(), b.first.end()));
  h5.dataset(root + "/bodies/count", std::vector<double>(b.count.begin(), b.count.end()));
  h5.dataset(root + "/bodies/first_particle", {static_cast<double>(b.firstParticle)});
}

dem::Bodies readBodies(const Hdf5Reader& h5, std::size_t particles, const std::string& root) {
  const fs::path& file = h5.file();
  dem::Bodies b;
  const std::pair<const char*, std::vector<double>*> scalars[] = {
      {"x", &b.x}, {"y", &b.y}, {"z", &b.z}, {"vx", &b.vx}, {"vy", &b.vy}, {"vz", &b.vz},
      {"fx", &b.fx}, {"fy", &b.fy}, {"fz", &b.fz}, {"mass", &b.mass}, {"inv_mass", &b.invMass}};
  for (const auto& [name, v] : scalars) *v = h5.dataset((root + "/bodies/") + name);
  const std::size_t n = b.x.size();
  for (const auto& [name, v] : scalars)
    if (v->size() != n) throw InputError(file.string() + ": body array " + name + " of the wrong length");
  b.q = unflat<4>(h5.dataset(root + "/bodies/q"), n, file, "body orientations");
  b.L = unflat<3>(h5.dataset(root + "/bodies/L"), n, file, "body angular momenta");
  b.torque = unflat<3>(h5.dataset(root + "/bodies/torque"), n, file, "body torques");
  b.inertia = unflat<3>(h5.dataset(root + "/bodies/inertia"), n, file, "body inertias");
  const auto first = h5.dataset(root + "/bodies/first"), count = h5.dataset(root + "/bodies/count");
  if (first.size() != n || count.size() != n) throw InputError(file.string() + ": body sphere ranges of the wrong length");
  const auto offset = h5.dataset(root + "/bodies/offset");
  b.offset = unflat<3>(offset, offset.size() / 3, file, "sphere offsets");
  const auto firstParticle = h5.dataset(root + "/bodies/first_particle");
  if (firstParticle.size() != 1 || !(firstParticle[0] >= 0.0 && firstParticle[0] <= static_cast<double>(particles)) ||
      firstParticle[0] != std::floor(firstParticle[0]))
    throw InputError(file.string() + ": the bodies' first particle is out of range");
  b.firstParticle = static_cast<std::size_t>(firstParticle[0]);
  for (std::size_t k = 0; k < n; ++k) {
    if (!(first[k] >= 0.0 && count[k] >= 1.0 && first[k] == std::floor(first[k]) && count[k] == std::floor(count[k]) &&
          first[k] >= static_cast<double>(b.firstParticle) && first[k] + count[k] <= static_cast<double>(particles) &&
          first[k] + count[k] - static_cast<double>(b.firstParticle) <= static_cast<double>(b.offset.size())))
      throw InputError(file.string() + ": body " + std::to_string(k) + ": its spheres are out of range (first, count)");
    b.first.push_back(static_cast<std::uint32_t>(first[k]));
    b.count.push_back(static_cast<std::uint32_t>(count[k]));
    const double qn = std::sqrt(b.q[k][0] * b.q[k][0] + b.q[k][1] * b.q[k][1] + b.q[k][2] * b.q[k][2] + b.q[k][3] * b.q[k][3]);
    const bool ok = std::isfinite(b.mass[k]) && b.mass[k] > 0.0 && std::fabs(b.invMass[k] * b.mass[k] - 1.0) <= 1e-9 &&
                    b.inertia[k][0] > 0.0 && b.inertia[k][1] > 0.0 && b.inertia[k][2] > 0.0 && finite(b.inertia[k].data(), 3) &&
                    std::fabs(qn - 1.0) <= 1e-6 && finite(b.L[k].data(), 3) && finite(b.torque[k].data(), 3) &&
                    std::isfinite(b.x[k] + b.y[k] + b.z[k] + b.vx[k] + b.vy[k] + b.vz[k] + b.fx[k] + b.fy[k] + b.fz[k]);
    if (!ok) throw InputError(file.string() + ": body " + std::to_string(k) + ": mass, inertia, orientation or motion damaged");
  }
  for (const auto& o : b.offset)
    if (!finite(o.data(), 3)) throw InputError(file.string() + ": a sphere offset is not finite");
  return b;
}

/// The step of a file named checkpoint_<digits>.h5 (temporaries start with '.').
std::optional<long> stepOf(const fs::path& p) {
  const std::string f = p.filename().string(), head = "checkpoint_", tail = ".h5";
  if (f.size() <= head.size() + tail.size() || f.compare(0, head.size(), head) != 0 ||
      f.compare(f.size() - tail.size(), tail.size(), tail) != 0)
    return std::nullopt;
  const std::string digits = f.substr(head.size(), f.size() - head.size() - tail.size());
  if (digits.size() > 18 || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) return std::nullopt;
  return std::stol(digits);
}

}  // namespace

bool differsOnlyByLongerMaxTau(const std::string& saved, const std::string& now) {
  if (resolvedWithout(saved, "steady", "max_tau") != resolvedWithout(now, "steady", "max_tau")) return false;
  const auto before = resolvedValue(saved, "steady", "max_tau"), after = resolvedValue(now, "steady", "max_tau");
  if (!before || !after) return false;
  try {
    return std::stod(*after) > std::stod(*before);
  } catch (const std::exception&) {
    return false;
  }
}

std::vector<double> stacked(const std::vector<DemSnapshot>& snaps, std::vector<double> DemSnapshot::*field) {
  std::vector<double> out;
  for (const auto& s : snaps) out.insert(out.end(), (s.*field).begin(), (s.*field).end());
  return out;
}

DemSnapshot takeSnapshot(const dem::DemEngine& engine) {
  // In the order the run began with: the engine renumbers its spheres, a snapshot's sphere k is
  // the same sphere in every snapshot.
  const auto& p = engine.particles();
  const auto& origin = engine.origin();
  const std::size_t n = p.size();
  DemSnapshot s;
  s.time = engine.time();
  s.step = engine.steps();
  s.position.resize(3 * n);
  s.velocity.resize(3 * n);
  s.omega.resize(3 * n);
  const dem::Bodies* b = engine.bodies();
  if (b) s.orientation.resize(4 * n);
  // Sphere i of the engine goes to row origin[i].
  const auto put = [](std::vector<double>& rows, std::size_t k, double x, double y, double z) {
    rows[3 * k] = x;
    rows[3 * k + 1] = y;
    rows[3 * k + 2] = z;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = origin[i];
    put(s.position, k, p.x[i], p.y[i], p.z[i]);
    put(s.velocity, k, p.vx[i], p.vy[i], p.vz[i]);
    put(s.omega, k, p.wx[i], p.wy[i], p.wz[i]);
    if (b) {
      const auto& q = p.body[i] >= 0 ? b->q[static_cast<std::size_t>(p.body[i])] : dem::Quaternion{1.0, 0.0, 0.0, 0.0};
      std::copy(q.begin(), q.end(), s.orientation.begin() + static_cast<long>(4 * k));
    }
  }
  return s;
}

void writeEngineState(Hdf5Writer& h5, const dem::EngineState& st, const std::string& root) {
  for (const auto& [name, field] : kParticleFields) h5.dataset((root + "/particles/") + name, st.particles.*field);
  const std::size_t np = st.pairs.size();
  std::vector<double> i(np), j(np), meff(np), sqrtMeff(np), xi(3 * np), touching(np);
  for (std::size_t k = 0; k < np; ++k) {
    const auto& q = st.pairs[k];
    i[k] = q.i;
    j[k] = q.j;
    meff[k] = q.mEff;
    sqrtMeff[k] = q.sqrtMEff;
    std::copy(q.xi.begin(), q.xi.end(), xi.begin() + static_cast<long>(3 * k));
    touching[k] = q.touching ? 1.0 : 0.0;
  }
  h5.dataset(root + "/pairs/i", i);
  h5.dataset(root + "/pairs/j", j);
  h5.dataset(root + "/pairs/m_eff", meff);
  h5.dataset(root + "/pairs/sqrt_m_eff", sqrtMeff);
  h5.dataset(root + "/pairs/xi", xi, {np, 3});
  h5.dataset(root + "/pairs/touching", touching);
  h5.dataset(root + "/list/x0", st.listX0);
  h5.dataset(root + "/list/y0", st.listY0);
  h5.dataset(root + "/list/z0", st.listZ0);
  h5.dataset(root + "/list/frame", std::vector<double>(st.listFrame.begin(), st.listFrame.end()));
  h5.dataset(root + "/list/built_step", std::vector<double>{static_cast<double>(st.listBuiltStep)});
  h5.dataset(root + "/wall_xi", flatten(st.wallXi), {st.wallXi.size(), 3});
  if (!st.origin.empty()) h5.dataset(root + "/particles/origin", std::vector<double>(st.origin.begin(), st.origin.end()));
  if (!st.particles.body.empty())
    h5.dataset(root + "/particles/body", std::vector<double>(st.particles.body.begin(), st.particles.body.end()));
  if (st.bodies) writeBodies(h5, *st.bodies, root);
  if (st.bodies && !st.bodyOrigin.empty())
    h5.dataset(root + "/bodies/origin", std::vector<double>(st.bodyOrigin.begin(), st.bodyOrigin.end()));
  h5.dataset(root + "/clock", {st.time, st.maxOverlapSeen, static_cast<double>(st.steps), static_cast<double>(st.collisions),
                               static_cast<double>(st.listRebuilds)});
}

void writeRunAttributes(Hdf5Writer& h5, const std::vector<std::pair<std::string, double>>& values) {
  h5.group("/run");
  for (const auto& [name, v] : values) h5.attribute("/run", name, v);
}

double runAttribute(const Hdf5Reader& h5, const std::string& name) {
  if (!h5.hasAttribute("/run", name)) throw InputError(h5.file().string() + ": the run's progress has no '" + name + "'");
  const double v = h5.realAttribute("/run", name);
  if (!std::isfinite(v)) throw InputError(h5.file().string() + ": the run's progress '" + name + "' is not finite");
  return v;
}

double runThreadSeconds(const Hdf5Reader& h5, double wallSeconds) {
  if (!h5.hasAttribute("/run", "thread_s")) {
    // Written before thread_s: its processes ran on the threads its record names.
    const double threads = h5.hasAttribute("/", "threads") ? h5.realAttribute("/", "threads") : 1.0;
    if (!(threads >= 1.0 && threads <= 1e6)) throw InputError(h5.file().string() + ": 'threads' is not a thread count");
    return wallSeconds * threads;
  }
  const double v = runAttribute(h5, "thread_s");
  if (v < 0.0) throw InputError(h5.file().string() + ": the run's progress 'thread_s' is negative");
  return v;
}

long runCount(const Hdf5Reader& h5, const std::string& name, double lo, double hi) {
  const double v = runAttribute(h5, name);
  if (v != std::floor(v) || v < lo || v > hi)
    throw InputError(h5.file().string() + ": the run's progress '" + name + "' = " + std::to_string(v) + " is not a whole number in [" +
                     std::to_string(static_cast<long long>(lo)) + ", " + std::to_string(static_cast<long long>(hi)) + "]");
  return static_cast<long>(v);
}

fs::path writeCheckpointFile(const fs::path& dir, long steps, const RunRecord& record, const std::string& protocol, double settledH,
                             const std::function<void(Hdf5Writer&)>& writeRun, int keep) {
  fs::create_directories(dir);
  const fs::path final = dir / ("checkpoint_" + std::to_string(steps) + ".h5");
  const fs::path temp = dir / (".checkpoint_" + std::to_string(steps) + ".h5.tmp");
  {
    Hdf5Writer h5(temp);
    record.write(h5, "/");
    h5.attribute("/", "format", std::string("granflow-dem-checkpoint"));
    h5.attribute("/", "format_version", static_cast<double>(kDemCheckpointVersion));
    h5.attribute("/", "protocol", protocol);
    h5.attribute("/", "settled_H", settledH);
    writeRun(h5);
    h5.dataset("/end_marker", {1.0});  // last: a file without it was cut short
    h5.close();
  }
  fs::rename(temp, final);
  // Keep the newest `keep`.
  const auto all = checkpointsNewestFirst(dir);
  for (std::size_t k = static_cast<std::size_t>(std::max(keep, 1)); k < all.size(); ++k) fs::remove(all[k]);
  return final;
}

fs::path writeDemCheckpoint(const fs::path& dir, const dem::EngineState& st, const DemRunProgress& pr, const RunRecord& record,
                            int keep) {
  const dem::ChuteRunProgress& c = pr.chute;
  return writeCheckpointFile(dir, st.steps, record, "dem", c.settledH, [&](Hdf5Writer& h5) {
    writeEngineState(h5, st);
    writeRunAttributes(h5, {{"phase", static_cast<double>(c.phase)}, {"step_in_phase", static_cast<double>(c.stepInPhase)},
                            {"quiet_checks", static_cast<double>(c.quiet)}});
    h5.dataset("/run/series/t", c.t);
    h5.dataset("/run/series/kinetic_energy", c.ke);
    h5.dataset("/run/series/u", c.u);
    h5.dataset("/run/series/h", c.h);
    h5.dataset("/run/series/phase", c.phaseOf);
    const std::size_t ns = pr.snapshots.size(), n = st.particles.size();
    std::vector<double> times, steps;
    for (const auto& s : pr.snapshots) { times.push_back(s.time); steps.push_back(static_cast<double>(s.step)); }
    h5.dataset("/run/snapshots/time", times);
    h5.dataset("/run/snapshots/step", steps);
    h5.dataset("/run/snapshots/position", stacked(pr.snapshots, &DemSnapshot::position), {ns, n, 3});
    h5.dataset("/run/snapshots/velocity", stacked(pr.snapshots, &DemSnapshot::velocity), {ns, n, 3});
    h5.dataset("/run/snapshots/omega", stacked(pr.snapshots, &DemSnapshot::omega), {ns, n, 3});
    if (ns > 0 && !pr.snapshots.front().orientation.empty())
      h5.dataset("/run/snapshots/orientation", stacked(pr.snapshots, &DemSnapshot::orientation), {ns, n, 4});
  }, keep);
}

CheckpointFile openCheckpoint(const fs::path& file) {
  if (fs::exists(file) && fs::file_size(file) == 0) throw InputError(file.string() + ": empty checkpoint (zero length)");
  const Hdf5Reader h5(file);
  const std::string format = h5.hasAttribute("/", "format") ? h5.stringAttribute("/", "format") : "";
  if (format.empty() && !h5.exists("/end_marker"))
    throw InputError(file.string() + ": not a granflow checkpoint (no format attribute, no end marker; checkpoints are "
                     "<output.dir>/checkpoints/checkpoint_<step>.h5)");
  if (format != "granflow-dem-checkpoint") throw InputError(file.string() + ": not a granflow DEM checkpoint (format '" + format + "')");
  if (!h5.exists("/end_marker")) throw InputError(file.string() + ": no end marker (the write was cut short)");
  const double version = h5.realAttribute("/", "format_version");
  if (version == 1)
    throw InputError(file.string() + ": checkpoint format version 1, of a granflow before the campaign release (its progress "
                     "is a positional array, and granflow dem now samples the pluviation at the rest test's cadence, so such a run "
                     "would not continue bit for bit): start the run anew, or finish it with the granflow that wrote it");
  // Version 2 predates the spheres' renumbering: its spheres are in their original order.
  if (version != kDemCheckpointVersion && version != 2)
    throw InputError(file.string() + ": checkpoint format version " + std::to_string(static_cast<int>(version)) + ", this granflow reads versions 2 and " +
                     std::to_string(kDemCheckpointVersion));
  CheckpointFile c;
  c.file = file;
  c.scene = h5.stringAttribute("/", "scene");
  c.protocol = h5.hasAttribute("/", "protocol") ? h5.stringAttribute("/", "protocol") : "dem";
  if (c.protocol != "dem" && c.protocol != "steady" && c.protocol != "hstop")
    throw InputError(file.string() + ": unknown protocol '" + c.protocol + "'");
  c.settledH = h5.realAttribute("/", "settled_H");
  if (!std::isfinite(c.settledH) || c.settledH < 0.0) throw InputError(file.string() + ": settled_H is not a thickness");
  // An h_stop checkpoint's state is the settled bed itself (every trial starts from it).
  c.bedOnly = c.protocol == "hstop";
  c.state = readEngineState(h5, c.bedOnly ? "/bed" : "/engine");
  return c;
}

CheckpointFile openCheckpointOrNewest(const fs::path& path, std::ostream& messages) {
  if (fs::is_directory(path)) {
    auto c = loadNewest<CheckpointFile>(path, messages, openCheckpoint);
    if (!c) throw InputError(path.string() + ": no usable checkpoint in this directory");
    return std::move(*c);
  }
  if (!fs::exists(path)) throw InputError(path.string() + ": no such checkpoint file");
  return openCheckpoint(path);
}

dem::EngineState readEngineState(const Hdf5Reader& h5, const std::string& root) {
  const fs::path& file = h5.file();
  dem::EngineState state;
  auto& st = state;
  for (const auto& [name, field] : kParticleFields) st.particles.*field = h5.dataset((root + "/particles/") + name);
  const std::size_t n = st.particles.x.size();
  for (const auto& [name, field] : kParticleFields)
    if ((st.particles.*field).size() != n) throw InputError(file.string() + ": particle array " + name + " has the wrong length");
  const auto i = h5.dataset(root + "/pairs/i"), j = h5.dataset(root + "/pairs/j"), meff = h5.dataset(root + "/pairs/m_eff"),
             sqrtMeff = h5.dataset(root + "/pairs/sqrt_m_eff"), xi = h5.dataset(root + "/pairs/xi"),
             touching = h5.dataset(root + "/pairs/touching");
  const std::size_t np = i.size();
  if (j.size() != np || meff.size() != np || sqrtMeff.size() != np || touching.size() != np || xi.size() != 3 * np)
    throw InputError(file.string() + ": pair arrays of different lengths");
  st.pairs.resize(np);
  for (std::size_t k = 0; k < np; ++k) {
    if (!(i[k] >= 0 && j[k] > i[k] && j[k] < static_cast<double>(n)) || i[k] != std::floor(i[k]) || j[k] != std::floor(j[k]))
      throw InputError(file.string() + ": pair " + std::to_string(k) + ": index out of range or not a whole number");
    if (!(std::isfinite(meff[k]) && meff[k] > 0.0 && std::isfinite(sqrtMeff[k]) && std::fabs(sqrtMeff[k] * sqrtMeff[k] - meff[k]) <= 1e-9 * meff[k]) ||
        !(touching[k] == 0.0 || touching[k] == 1.0) || !finite(&xi[3 * k], 3) ||
        // the engine releases a spring when its contact ends (a pair out of contact holds none)
        (touching[k] == 0.0 && (xi[3 * k] != 0.0 || xi[3 * k + 1] != 0.0 || xi[3 * k + 2] != 0.0)))
      throw InputError(file.string() + ": pair " + std::to_string(k) + ": effective mass, spring or contact flag damaged");
    auto& q = st.pairs[k];
    q.i = static_cast<std::uint32_t>(i[k]);
    q.j = static_cast<std::uint32_t>(j[k]);
    q.mEff = meff[k];
    q.sqrtMEff = sqrtMeff[k];
    q.xi = {xi[3 * k], xi[3 * k + 1], xi[3 * k + 2]};
    q.touching = touching[k] != 0.0;
  }
  st.listX0 = h5.dataset(root + "/list/x0");
  st.listY0 = h5.dataset(root + "/list/y0");
  st.listZ0 = h5.dataset(root + "/list/z0");
  if (st.listX0.size() != n || st.listY0.size() != n || st.listZ0.size() != n)
    throw InputError(file.string() + ": Verlet reference positions of the wrong length");
  const auto wall = h5.dataset(root + "/wall_xi");
  if (wall.size() != 3 * n) throw InputError(file.string() + ": wall springs of the wrong length");
  st.wallXi.resize(n);
  for (std::size_t k = 0; k < n; ++k) st.wallXi[k] = {wall[3 * k], wall[3 * k + 1], wall[3 * k + 2]};
  const auto clock = h5.dataset(root + "/clock");
  if (clock.size() != 5) throw InputError(file.string() + ": clock of the wrong length");
  // time, largest overlap seen, steps, collisions, list rebuilds: finite, >= 0; counts whole.
  for (std::size_t k = 0; k < 5; ++k)
    if (!(std::isfinite(clock[k]) && clock[k] >= 0.0 && clock[k] <= 1e18 && (k < 2 || clock[k] == std::floor(clock[k]))))
      throw InputError(file.string() + ": the engine clock is damaged (time, steps and counts must be finite, >= 0, counts whole)");
  st.time = clock[0];
  st.maxOverlapSeen = clock[1];
  st.steps = static_cast<long>(clock[2]);
  st.collisions = static_cast<long>(clock[3]);
  st.listRebuilds = static_cast<long>(clock[4]);
  // The list test's frame (absent before 2026-12-25: none, the plain displacement test).
  if (h5.exists(root + "/list/frame")) {
    const auto frame = h5.dataset(root + "/list/frame");
    const auto built = h5.exists(root + "/list/built_step") ? h5.dataset(root + "/list/built_step") : std::vector<double>();
    if (frame.size() != 4 || !finite(frame.data(), 4) || built.size() != 1 || !(built[0] >= 0.0 && built[0] <= clock[2] && built[0] == std::floor(built[0])))
      throw InputError(file.string() + ": the Verlet list's frame or build step is damaged (4 finite values; a whole step, at most the engine's)");
    st.listFrame = {frame[0], frame[1], frame[2], frame[3]};
    st.listBuiltStep = static_cast<long>(built[0]);
  } else {
    st.listBuiltStep = st.steps;
  }
  if (h5.exists(root + "/particles/body")) {
    const auto body = h5.dataset(root + "/particles/body");
    if (body.size() != n) throw InputError(file.string() + ": body ids of the wrong length");
    st.particles.body.clear();
    for (double v : body) {
      if (!(v >= -1.0 && v < 2147483647.0 && v == std::floor(v))) throw InputError(file.string() + ": a body id is not a whole number >= -1");
      st.particles.body.push_back(static_cast<std::int32_t>(v));
    }
  }
  // The renumbering (version 3; absent: the original order): a permutation of 0 .. count - 1.
  auto numbering = [&](const std::string& name, std::size_t count, std::vector<std::uint32_t>& out) {
    if (!h5.exists(root + "/" + name)) return;
    const auto origin = h5.dataset(root + "/" + name);
    std::vector<char> seen(count, 0);
    if (origin.size() != count) throw InputError(file.string() + ": the numbering " + name + " has the wrong length");
    for (double v : origin) {
      if (!(v >= 0.0 && v < static_cast<double>(count) && v == std::floor(v)) || seen[static_cast<std::size_t>(v)])
        throw InputError(file.string() + ": the numbering " + name + " is not a permutation of 0.." + std::to_string(count - 1));
      seen[static_cast<std::size_t>(v)] = 1;
      out.push_back(static_cast<std::uint32_t>(v));
    }
  };
  numbering("particles/origin", n, st.origin);
  if (h5.exists(root + "/bodies")) {
    st.bodies = readBodies(h5, n, root);
    numbering("bodies/origin", st.bodies->size(), st.bodyOrigin);
  }
  checkEngineState(st, file);
  return state;
}

DemCheckpoint readDemCheckpoint(const fs::path& file) {
  CheckpointFile f = openCheckpoint(file);
  if (f.protocol != "dem")
    throw InputError(file.string() + ": a checkpoint of granflow " + f.protocol + ", not of granflow dem (use it with granflow " + f.protocol + " --resume)");
  DemCheckpoint c;
  c.file = file;
  c.scene = f.scene;
  c.state = std::move(f.state);
  const std::size_t n = c.state.particles.size();
  const Hdf5Reader h5(file);
  auto& pr = c.progress;
  auto& ch = pr.chute;
  ch.phase = static_cast<dem::ChutePhase>(runCount(h5, "phase", 0, 2));
  ch.stepInPhase = runCount(h5, "step_in_phase", 0, 1e17);
  ch.quiet = static_cast<int>(runCount(h5, "quiet_checks", 0, dem::kRestChecks));
  ch.settledH = f.settledH;
  ch.t = h5.dataset("/run/series/t");
  ch.ke = h5.dataset("/run/series/kinetic_energy");
  ch.u = h5.dataset("/run/series/u");
  ch.h = h5.dataset("/run/series/h");
  ch.phaseOf = h5.dataset("/run/series/phase");
  const std::size_t ns0 = ch.t.size();
  if (ch.ke.size() != ns0 || ch.u.size() != ns0 || ch.h.size() != ns0 || ch.phaseOf.size() != ns0)
    throw InputError(file.string() + ": time series of different lengths");
  const auto times = h5.dataset("/run/snapshots/time"), steps = h5.dataset("/run/snapshots/step");
  const auto pos = h5.dataset("/run/snapshots/position"), vel = h5.dataset("/run/snapshots/velocity"),
             om = h5.dataset("/run/snapshots/omega");
  const std::size_t ns = times.size();
  const auto orient = h5.exists("/run/snapshots/orientation") ? h5.dataset("/run/snapshots/orientation") : std::vector<double>{};
  if (!orient.empty() && orient.size() != ns * n * 4) throw InputError(file.string() + ": snapshot orientations of the wrong shape");
  if (pos.size() != ns * n * 3 || vel.size() != pos.size() || om.size() != pos.size() || steps.size() != ns)
    throw InputError(file.string() + ": snapshot arrays of the wrong shape");
  for (std::size_t s = 0; s < ns; ++s) {
    DemSnapshot snap;
    snap.time = times[s];
    snap.step = static_cast<long>(steps[s]);
    const auto from = static_cast<long>(s * n * 3), to = static_cast<long>((s + 1) * n * 3);
    snap.position.assign(pos.begin() + from, pos.begin() + to);
    snap.velocity.assign(vel.begin() + from, vel.begin() + to);
    snap.omega.assign(om.begin() + from, om.begin() + to);
    if (!orient.empty())
      snap.orientation.assign(orient.begin() + static_cast<long>(s * n * 4), orient.begin() + static_cast<long>((s + 1) * n * 4));
    pr.snapshots.push_back(std::move(snap));
  }
  return c;
}

void refuseEarlierCheckpoints(const fs::path& checkpointDir) {
  const auto earlier = checkpointsNewestFirst(checkpointDir);
  if (earlier.empty()) return;
  throw InputError(checkpointDir.string() + " holds " + std::to_string(earlier.size()) + " checkpoint(s) of an earlier run (newest " +
                   earlier.front().filename().string() + "): continue it with --resume, or give another [output] dir, or remove them "
                   "to start anew");
}

std::vector<fs::path> checkpointsNewestFirst(const fs::path& dir) {
  std::vector<std::pair<long, fs::path>> all;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir)) {
      // Only regular files are checkpoints: a directory, FIFO or symlink loop of that name is passed over.
      std::error_code ec;
      if (!e.is_regular_file(ec)) continue;
      if (auto s = stepOf(e.path())) all.emplace_back(*s, e.path());
    }
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<fs::path> out;
  for (auto& [step, path] : all) out.push_back(std::move(path));
  return out;
}

}  // namespace granflow::app
