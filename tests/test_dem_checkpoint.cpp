// Checkpoints and resume (docs/physics.md §6): the engine state round-trips exactly, a resumed run
// is bit-identical to an uninterrupted one (also after SIGKILL at arbitrary moments, checkpoint
// writes included), damaged checkpoints are detected with a message and the previous one is used;
// the XDMF sidecar points at datasets that exist with the declared shapes.
#include <catch2/catch.hpp>
#include <sys/stat.h>
#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include "Hdf5Damage.hpp"

#include "TestSupport.hpp"
#include "granflow/app/DemCheckpoint.hpp"
#include "granflow/app/Hdf5File.hpp"
#include "granflow/app/RunRecord.hpp"
#include "granflow/dem/Chute.hpp"
#include "granflow/dem/DemEngine.hpp"

using namespace granflow;
using namespace granflow::test;
namespace fs = std::filesystem;

namespace {

dem::DemSettings smallChute(dem::Chute& c) {
  dem::ChuteSpec s;
  s.L = 6.0;
  s.W = 4.0;
  s.H = 3.0;
  c = dem::buildChute(s);
  dem::DemSettings ds = softChuteSettings(c);
  ds.renumberSpheres = true;  // the numbering travels with the checkpoint
  return ds;
}

bool renumbered(const std::vector<std::uint32_t>& origin) {
  for (std::size_t k = 0; k < origin.size(); ++k)
    if (origin[k] != k) return true;
  return false;
}

void requireIdentical(const dem::Particles& a, const dem::Particles& b) {
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    REQUIRE(a.x[i] == b.x[i]);
    REQUIRE(a.y[i] == b.y[i]);
    REQUIRE(a.z[i] == b.z[i]);
    REQUIRE(a.vx[i] == b.vx[i]);
    REQUIRE(a.vz[i] == b.vz[i]);
    REQUIRE(a.wy[i] == b.wy[i]);
    REQUIRE(a.fx[i] == b.fx[i]);
  }
}

/// Checkpoints in dir that were written to the end (temporaries, cut short by a kill, start with '.').
int finishedCheckpoints(const fs::path& dir) {
  int n = 0;
  if (fs::exists(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".h5" && e.path().filename().string()[0] != '.') ++n;
  return n;
}


const std::string kRun =
    "dem --set chute.length_d=8 --set chute.width_d=4 --set chute.thickness_d=4 --set contact.preset=smoke"
    " --set chute.settle_max_tau=20 --set chute.accelerate_time_tau=1 --set chute.t_end_tau=6 --set chute.theta_deg=26"
    " --set chute.snapshot_interval_tau=2 --set output.figures=false";

}  // namespace

TEST_CASE("An engine continued from its state (and from a checkpoint file) is bit-identical", "[dem][checkpoint]") {
  dem::Chute c;
  dem::DemSettings ds = smallChute(c);
  const long total = 6000, k = 2500;
  dem::DemEngine straight(c.particles, ds);
  straight.run(2000);
  straight.setGravity(dem::tiltedGravity(30.0));  // a phase change inside the run
  straight.run(total - 2000);

  dem::DemEngine first(c.particles, ds);
  first.run(2000);
  first.setGravity(dem::tiltedGravity(30.0));
  first.run(k - 2000);
  dem::DemSettings tilted = ds;
  tilted.gravity = dem::tiltedGravity(30.0);
  SECTION("in memory") {
    dem::DemEngine resumed(first.state(), tilted);
    resumed.run(total - k);
    requireIdentical(straight.particles(), resumed.particles());
    CHECK(renumbered(first.origin()));
    CHECK(resumed.origin() == straight.origin());
    CHECK(resumed.time() == straight.time());
    CHECK(resumed.collisions() == straight.collisions());
    CHECK(resumed.neighbors().rebuilds() == straight.neighbors().rebuilds());
  }
  SECTION("through an HDF5 checkpoint") {
    TempDir d;
    const app::RunRecord record("test", "scene");
    app::DemRunProgress progress;
    progress.chute.t = {1.0, 2.0};
    progress.chute.ke = progress.chute.u = progress.chute.h = progress.chute.phaseOf = {0.5, 0.25};
    progress.chute.phase = dem::ChutePhase::Flow;
    progress.chute.settledH = 3.5;
    const auto file = app::writeDemCheckpoint(d / "c", first.state(), progress, record);
    const auto ckpt = app::readDemCheckpoint(file);
    CHECK(ckpt.progress.chute.t == progress.chute.t);
    CHECK(ckpt.progress.chute.phase == dem::ChutePhase::Flow);
    CHECK(ckpt.progress.chute.settledH == 3.5);
    CHECK(ckpt.scene == "scene");
    CHECK(ckpt.state.origin == first.origin());
    dem::DemEngine resumed(ckpt.state, tilted);
    resumed.run(total - k);
    requireIdentical(straight.particles(), resumed.particles());
    CHECK(resumed.origin() == straight.origin());
  }
}

TEST_CASE("A rod engine continued from a checkpoint file is bit-identical", "[dem][checkpoint][clump]") {
  dem::ChuteSpec spec;
  spec.aspectRatio = 2.0;
  spec.L = 4.0;
  spec.W = 3.0;
  spec.H = 2.0;
  const dem::Chute c = dem::buildChute(spec);
  dem::DemSettings ds = softChuteSettings(c);
  ds.renumberSpheres = true;
  auto straight = dem::startEngine(c.particles, c.bodies, ds);
  straight->run(8000);
  auto first = dem::startEngine(c.particles, c.bodies, ds);
  first->run(3000);
  TempDir d;
  const app::RunRecord record("test", "scene");
  app::DemRunProgress progress;
  progress.snapshots.push_back(app::takeSnapshot(*first));
  const auto ckpt = app::readDemCheckpoint(app::writeDemCheckpoint(d / "c", first->state(), progress, record));
  REQUIRE(ckpt.state.bodies);
  CHECK(ckpt.progress.snapshots.at(0).orientation == progress.snapshots[0].orientation);
  CHECK(renumbered(first->bodyOrigin()));
  CHECK(ckpt.state.bodyOrigin == first->bodyOrigin());
  CHECK(ckpt.state.origin == first->origin());
  dem::DemEngine resumed(ckpt.state, ds);
  resumed.run(5000);
  requireIdentical(straight->particles(), resumed.particles());
  const auto& a = *straight->bodies();
  const auto& b = *resumed.bodies();
  CHECK(a.q == b.q);
  CHECK(a.L == b.L);
  CHECK(a.x == b.x);
  CHECK(a.vz == b.vz);
  CHECK(resumed.bodyOrigin() == straight->bodyOrigin());
}

TEST_CASE("granflow dem --resume after SIGKILL reproduces the uninterrupted run bit for bit", "[cli][checkpoint]") {
  TempDir d;
  const auto whole = runGranflow(kRun + " --set output.dir=" + (d / "a").string());
  INFO(whole.output);
  REQUIRE(whole.status == 0);
  // Checkpoints every 0.2 tau (a few ms apart): kills land between and during writes.
  const std::string args = kRun + " --set chute.checkpoint_interval_tau=0.2 --set output.dir=" + (d / "b").string();
  int kills = 0, resumedKills = 0, fresh = 0, status = -1;
  bool resumedToEnd = false;
  std::string log;
  for (int attempt = 0; attempt < 40 && status != 0; ++attempt) {
    // Resume once a finished checkpoint exists; a kill before the first one (a slow machine,
    // or the sanitizer build, may still be raining the bed) means starting again, with twice
    // the time each such attempt.
    const bool resume = finishedCheckpoints(d / "b" / "checkpoints") > 0;
    // After six kills of resumed runs the run is left to finish: on a loaded machine a resume
    // may not get far before its kill, and the test is about resuming, not the machine's speed.
    const double delay = !resume ? 0.3 * std::pow(2.0, fresh++) : resumedKills >= 6 ? 600.0 : 0.15 + 0.07 * (attempt % 5);
    const auto r = runGranflowKilledAfter(args + (resume ? " --resume" : ""), delay);
    status = r.status;
    if (status != 0) {
      ++kills;
      resumedKills += resume ? 1 : 0;
    }
    resumedToEnd = resume && status == 0;
    log += r.output;
  }
  INFO(log);
  REQUIRE(status == 0);
  CHECK(kills >= 2);
  CHECK(resumedToEnd);  // the finished run is a resumed one
  CHECK(dataRows(d / "a" / "timeseries.csv") == dataRows(d / "b" / "timeseries.csv"));
  const app::Hdf5Reader a(d / "a" / "dem.h5"), b(d / "b" / "dem.h5");
  CHECK(a.dataset("/particles/all/position/value") == b.dataset("/particles/all/position/value"));
  CHECK(a.dataset("/particles/all/velocity/value") == b.dataset("/particles/all/velocity/value"));
  // Only the newest two checkpoints are kept; no temporaries are left behind... except the one
  // a kill may have cut short, which is never taken for a checkpoint.
  CHECK(finishedCheckpoints(d / "b" / "checkpoints") == 2);
}

TEST_CASE("Damaged checkpoints are reported and the previous one is used, none usable fails cleanly", "[cli][checkpoint]") {
  TempDir d;
  const std::string args = kRun + " --set chute.checkpoint_interval_tau=3 --set output.dir=" + (d / "o").string();
  REQUIRE(runGranflow(args).status == 0);
  std::vector<fs::path> ckpts;
  for (const auto& e : fs::directory_iterator(d / "o" / "checkpoints")) ckpts.push_back(e.path());
  std::sort(ckpts.begin(), ckpts.end(), [](const fs::path& x, const fs::path& y) {
    return std::stol(std::regex_replace(x.filename().string(), std::regex("\\D"), "")) <
           std::stol(std::regex_replace(y.filename().string(), std::regex("\\D"), ""));
  });
  REQUIRE(ckpts.size() == 2);
  const auto before = dataRows(d / "o" / "timeseries.csv");

  SECTION("truncated newest: falls back to the previous one with a message") {
    fs::resize_file(ckpts[1], fs::file_size(ckpts[1]) / 2);
    const auto r = runGranflow(args + " --resume");
    INFO(r.output);
    CHECK(r.status == 0);
    CHECK_THAT(r.output, Catch::Contains("is unusable") && Catch::Contains("trying the previous one") &&
                             Catch::Contains(ckpts[0].filename().string()));
    CHECK(dataRows(d / "o" / "timeseries.csv") == before);  // the same run, continued to the same end
  }
  SECTION("a directory, a FIFO and a symlink loop named like newer checkpoints are passed over") {
    fs::create_directory(d / "o" / "checkpoints" / "checkpoint_999999999.h5");
    std::ofstream(d / "o" / "checkpoints" / "checkpoint_999999999.h5" / "x") << "x";
    REQUIRE(::mkfifo((d / "o" / "checkpoints" / "checkpoint_999999998.h5").c_str(), 0644) == 0);
    fs::create_symlink("checkpoint_999999997.h5", d / "o" / "checkpoints" / "checkpoint_999999997.h5");
    const auto r = runGranflow(args + " --resume", "timeout 60 ");
    INFO(r.output);
    CHECK(r.status == 0);
    CHECK_THAT(r.output, Catch::Contains(ckpts[1].filename().string()));
    CHECK(dataRows(d / "o" / "timeseries.csv") == before);
  }
  SECTION("zero length and wrong version: both reported; nothing usable fails and overwrites nothing") {
    std::ofstream(ckpts[1], std::ios::trunc).close();
    {
      app::Hdf5Writer w(ckpts[0].string() + ".new");
      w.attribute("/", "format", std::string("granflow-dem-checkpoint"));
      w.attribute("/", "format_version", 99.0);
      w.dataset("/end_marker", {1.0});
      w.close();
    }
    fs::rename(ckpts[0].string() + ".new", ckpts[0]);
    const auto stamp = fs::last_write_time(d / "o" / "dem.h5");
    const auto r = runGranflow(args + " --resume");
    INFO(r.output);
    CHECK(r.status == 2);
    CHECK_THAT(r.output, Catch::Contains("zero length") && Catch::Contains("format version 99") &&
                             Catch::Contains("no usable checkpoint"));
    CHECK(fs::last_write_time(d / "o" / "dem.h5") == stamp);
  }
}

TEST_CASE("A checkpoint with a damaged field is refused by name before it touches the engine, and the older one used", "[cli][checkpoint]") {
  TempDir d;
  const std::string args = kRun + " --set chute.checkpoint_interval_tau=3 --set output.dir=" + (d / "o").string();
  REQUIRE(runGranflow(args).status == 0);
  const auto before = dataRows(d / "o" / "timeseries.csv");
  const fs::path dir = d / "o" / "checkpoints", pristine = d / "pristine";
  fs::copy(dir, pristine);
  struct Damage {
    std::string dataset;
    hsize_t index;
    double value;
    std::string message;
  };
  const double nan = std::nan(""), inf = HUGE_VAL;
  const std::vector<Damage> damages = {
      {"/engine/particles/radius", 40, 0.0, "particle 40: radius, mass or inverse mass out of range"},
      {"/engine/particles/radius", 41, -0.5, "particle 41: radius"},
      {"/engine/particles/mass", 42, 0.0, "particle 42: radius, mass or inverse mass"},
      {"/engine/particles/inv_mass", 43, inf, "particle array inv_mass holds a value that is not finite"},
      {"/engine/particles/vx", 44, nan, "particle array vx holds a value that is not finite"},
      {"/engine/pairs/i", 0, 0.5, "pair 0: index out of range or not a whole number"},
      {"/engine/pairs/m_eff", 1, -1.0, "pair 1: effective mass, spring or contact flag damaged"},
      {"/engine/clock", 0, nan, "the engine clock is damaged"},
      {"/engine/clock", 0, -3.0, "the engine clock is damaged"},
      {"/engine/clock", 2, 1.5, "the engine clock is damaged"},
      {"/engine/list/frame", 1, nan, "the Verlet list's frame or build step is damaged"},
      {"/engine/list/built_step", 0, 1e15, "the Verlet list's frame or build step is damaged"},
      // The renumbering (the smoke preset renumbers by position): the base keeps its place, so
      // origin[1] = 1 and writing 0 there repeats origin[0].
      {"/engine/particles/origin", 1, 0.0, "the numbering particles/origin is not a permutation"},
      {"/engine/particles/origin", 3, 2.5, "the numbering particles/origin is not a permutation"},
      {"/engine/particles/origin", 4, 1e9, "the numbering particles/origin is not a permutation"},
  };
  for (const auto& damage : damages) {
    INFO(damage.dataset << "[" << damage.index << "] = " << damage.value);
    fs::remove_all(dir);
    fs::copy(pristine, dir);
    std::vector<fs::path> ckpts = app::checkpointsNewestFirst(dir);
    REQUIRE(ckpts.size() == 2);
    overwrite(ckpts[0], damage.dataset, damage.index, damage.value);
    const auto r = runGranflow(args + " --resume");
    INFO(r.output);
    CHECK(r.status == 0);
    CHECK_THAT(r.output, Catch::Contains(damage.message) && Catch::Contains("trying the previous one"));
    CHECK(dataRows(d / "o" / "timeseries.csv") == before);
  }
  // Both damaged: exit 2, and the finished run's outputs are untouched.
  fs::remove_all(dir);
  fs::copy(pristine, dir);
  for (const auto& c : app::checkpointsNewestFirst(dir)) overwrite(c, "/engine/particles/radius", 7, -1.0);
  const auto stamp = fs::last_write_time(d / "o" / "dem.h5");
  const auto r = runGranflow(args + " --resume");
  CHECK(r.status == 2);
  CHECK_THAT(r.output, Catch::Contains("particle 7: radius") && Catch::Contains("no usable checkpoint"));
  CHECK(fs::last_write_time(d / "o" / "dem.h5") == stamp);
}

TEST_CASE("The XDMF sidecar names datasets that exist with the declared shapes and the Python reader loads the run", "[cli][checkpoint]") {
  TempDir d;
  REQUIRE(runGranflow(kRun + " --set output.dir=" + (d / "o").string()).status == 0);
  std::ifstream in(d / "o" / "dem.xdmf");
  const std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(xml.rfind("<?xml", 0) == 0);
  // Well formed at the level ParaView needs: every opened element is closed.
  const auto count = [&](const std::string& s) {
    std::size_t c = 0;
    for (auto p = xml.find(s); p != std::string::npos; p = xml.find(s, p + 1)) ++c;
    return c;
  };
  CHECK(count("<Grid ") == count("</Grid>"));
  CHECK(count("<DataItem ") == count("</DataItem>"));
  CHECK(count("<Attribute ") == count("</Attribute>"));
  const app::Hdf5Reader h5(d / "o" / "dem.h5");
  const std::regex item(R"re(<DataItem Dimensions="([0-9 ]+)" NumberType="Float" Precision="8" Format="HDF">dem\.h5:([^<]+)</DataItem>)re");
  int checked = 0;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), item); it != std::sregex_iterator(); ++it) {
    std::vector<unsigned long long> declared, actual;
    std::istringstream dims((*it)[1].str());
    for (unsigned long long v; dims >> v;) declared.push_back(v);
    h5.dataset((*it)[2].str(), &actual);
    INFO((*it)[2].str());
    CHECK(declared == actual);
    ++checked;
  }
  CHECK(checked >= 6);
  const std::string python = GRANFLOW_PYTHON;
  const std::string probe = python + " -c 'import h5py, numpy' > /dev/null 2>&1";
  if (std::system(probe.c_str()) != 0) {
    WARN("python3-h5py missing: the Python reader round trip is skipped");
    return;
  }
  const std::string script = "import sys; sys.path.insert(0, '" + std::string(GRANFLOW_SOURCE_DIR) + "/scripts'); import granflow_dem; "
                             "r = granflow_dem.load('" + (d / "o" / "dem.h5").string() + "'); "
                             "print(r['position'].shape, repr(float(r['position'][-1, -1, 2])), int(r['fixed'].sum()))";
  const auto out = std::system((python + " -c \"" + script + "\" > " + (d / "py.txt").string()).c_str());
  REQUIRE(out == 0);
  std::ifstream py(d / "py.txt");
  const std::string line((std::istreambuf_iterator<char>(py)), std::istreambuf_iterator<char>());
  std::vector<unsigned long long> dims;
  const auto pos = h5.dataset("/particles/all/position/value", &dims);
  std::ostringstream expect;
  expect.precision(17);
  expect << "(" << dims[0] << ", " << dims[1] << ", 3)";
  CHECK_THAT(line, Catch::StartsWith(expect.str()));
  // The last particle's z in the last snapshot, to full precision (Python's repr round-trips).
  const double z = pos.back();
  double parsed = 0.0;
  std::istringstream(line.substr(expect.str().size())) >> parsed;
  CHECK(parsed == z);
}

TEST_CASE("Rods' snapshots give each sphere's rod axis, along the line through its rod's spheres, in dem.h5 and dem.xdmf", "[cli][checkpoint]") {
  TempDir d;
  REQUIRE(runGranflow(kRun + " --set chute.ar=2 --set output.dir=" + (d / "o").string()).status == 0);
  const app::Hdf5Reader h5(d / "o" / "dem.h5");
  std::vector<unsigned long long> qDims, aDims;
  const auto q = h5.dataset("/particles/all/orientation/value", &qDims);
  const auto axis = h5.dataset("/particles/all/axis/value", &aDims);
  const auto pos = h5.dataset("/particles/all/position/value");
  const auto body = h5.dataset("/particles/all/body");
  REQUIRE(qDims.size() == 3);
  REQUIRE(aDims == std::vector<unsigned long long>{qDims[0], qDims[1], 3});
  const std::size_t n = qDims[1], last = qDims[0] - 1;
  const auto box = h5.dataset("/particles/all/box/edges");
  int rodsChecked = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double* a = &axis[(last * n + i) * 3];
    const double* w = &q[(last * n + i) * 4];
    // The body x axis rotated by the quaternion (first column of its rotation matrix).
    const double ex[3] = {1.0 - 2.0 * (w[2] * w[2] + w[3] * w[3]), 2.0 * (w[1] * w[2] + w[0] * w[3]), 2.0 * (w[1] * w[3] - w[0] * w[2])};
    for (int c = 0; c < 3; ++c) CHECK(a[c] == Approx(ex[c]).margin(1e-12));
    CHECK(std::hypot(a[0], a[1], a[2]) == Approx(1.0).epsilon(1e-12));
    // An AR 2 rod is two touching spheres: the line between their centres is the axis (up to
    // its sign), unless the pair straddles a periodic edge.
    if (i + 1 < n && body[i] >= 0.0 && body[i + 1] == body[i]) {
      double s[3], len = 0.0;
      for (int c = 0; c < 3; ++c) {
        s[c] = pos[(last * n + i + 1) * 3 + c] - pos[(last * n + i) * 3 + c];
        len += s[c] * s[c];
      }
      len = std::sqrt(len);
      if (std::fabs(s[0]) > 0.5 * box[0] || std::fabs(s[1]) > 0.5 * box[1]) continue;
      const double dot = (s[0] * a[0] + s[1] * a[1] + s[2] * a[2]) / len;
      CHECK(std::fabs(dot) == Approx(1.0).epsilon(1e-9));
      ++rodsChecked;
    }
  }
  CHECK(rodsChecked > 20);
  std::ifstream in(d / "o" / "dem.xdmf");
  const std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK_THAT(xml, Catch::Contains("<Attribute Name=\"axis\" AttributeType=\"Vector\"") &&
                      Catch::Contains("<Attribute Name=\"orientation\" AttributeType=\"Matrix\"") &&
                      Catch::Contains("dem.h5:/particles/all/axis/value") && Catch::Contains("dem.h5:/particles/all/orientation/value"));
}
