// granflow campaign: the plan from [[campaign.ar]] entries, a micro campaign (one h_stop run and
// a warm-start chain of two steady runs) whose results do not depend on the schedule, survive
// SIGKILL at any moment, import into a fresh directory, record a failed run without blocking the
// others, and refuse a second process on the same directory; the smoke example end to end.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <fstream>
#include <regex>
#include <map>
#include <set>
#include <sstream>

#include "TestSupport.hpp"
#include "granflow/app/Campaign.hpp"
#include "granflow/app/CampaignPlan.hpp"
#include "granflow/app/ContractTables.hpp"
#include "granflow/app/DemCheckpoint.hpp"
#include "granflow/app/Hdf5File.hpp"
#include "granflow/app/InputError.hpp"

using namespace granflow;
using namespace granflow::test;
namespace fs = std::filesystem;

namespace {

const char* kMicro = R"(
[chute]
length_d = 6.0
width_d = 3.0
settle_max_tau = 20.0
checkpoint_interval_tau = 0.5

[contact]
preset = "smoke"

[hstop]
theta_low_deg = 8.0  # stops at every seed tried (1-8, build 2026-12-25; at 10 and 12 deg one seed in eight creeps on at Fr 0.05 through the smoke window)
theta_high_deg = 34.0
resolution_deg = 5.0

[steady]
max_tau = 8.0

[campaign]
warm_start = true
fit = false

[[campaign.ar]]
ar = 1.0
hstop_thickness_d = [3.0]
steady_theta_deg = [24.0, 27.0]
steady_thickness_d = [4.0]

[output]
figures = false
)";

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); !from.empty() && at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
  return s;
}

// Attributes that record how and when a file was made, not what it holds.
const std::set<std::string> kProvenance = {"command",   "wall_time_s", "created", "wall_time_all_processes_s", "thread_time_all_processes_s",
                                           "threads",   "resumed_from"};

// Everything an HDF5 file holds but its provenance, as text (paths under `root` made relative).
std::string h5Content(const fs::path& file, const std::vector<std::string>& roots) {
  const app::Hdf5Reader h5(file);
  std::ostringstream s;
  std::vector<std::string> objects = {"/"};
  for (const auto& o : h5.objects()) {
    objects.push_back(o.path);
    if (o.dataset) {
      s << o.path << " =";
      for (double v : h5.dataset(o.path)) s << " " << std::setprecision(17) << v;
      s << "\n";
    }
  }
  for (const auto& o : objects)
    for (const auto& a : h5.attributeNames(o))
      if (!kProvenance.count(a)) {
        std::string text = h5.attributeText(o, a);
        for (const auto& root : roots) text = replaceAll(text, root, "<campaign>");
        s << o << "@" << a << " = " << text << "\n";
      }
  return s.str();
}

// The data rows of a CSV without its wall-time column (error_vs_time.csv records the cost).
std::string dataWithoutWallTime(const fs::path& file) {
  std::istringstream in(dataRows(file));
  std::string line, out;
  int wall = -1;
  bool header = true;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (header)
      for (std::size_t k = 0; k < cells.size(); ++k)
        if (cells[k] == "wall_s") wall = static_cast<int>(k);
    header = false;
    for (std::size_t k = 0; k < cells.size(); ++k)
      if (static_cast<int>(k) != wall) out += cells[k] + ",";
    out += "\n";
  }
  return out;
}

// A finished run's files as text, provenance left out: CSV data rows (no wall times), HDF5
// contents, the scene and the outcome's status, result, reason and steps; the campaign
// directories in `roots` (an imported run names the one it was made in) read "<campaign>".
std::map<std::string, std::string> runFiles(const fs::path& dir, const std::vector<std::string>& roots) {
  std::map<std::string, std::string> out;
  for (const auto& run : fs::directory_iterator(dir / "runs"))
    for (const auto& f : fs::directory_iterator(run.path())) {
      if (!f.is_regular_file()) continue;
      const std::string name = run.path().filename().string() + "/" + f.path().filename().string();
      const std::string ext = f.path().extension().string();
      if (f.path().filename() == "log.txt") continue;
      if (ext == ".csv") out[name] = dataWithoutWallTime(f.path());
      else if (ext == ".h5") out[name] = h5Content(f.path(), roots);
      else if (f.path().filename() == "scene.toml") out[name] = replaceAll(slurp(f.path()), dir.string(), "<campaign>");
      else if (f.path().filename() == "outcome.toml") {
        std::istringstream in(slurp(f.path()));
        std::string line, kept;
        while (std::getline(in, line))
          if (std::regex_search(line, std::regex("^(status|result|reason|steps) = "))) kept += line + "\n";
        out[name] = kept;
      } else {
        out[name] = "unexpected file";
      }
    }
  return out;
}

void requireSameRuns(const fs::path& a, const fs::path& b) {
  const std::vector<std::string> roots = {a.string(), b.string()};
  const auto fa = runFiles(a, roots), fb = runFiles(b, roots);
  std::vector<std::string> na, nb;
  for (const auto& [k, v] : fa) na.push_back(k);
  for (const auto& [k, v] : fb) nb.push_back(k);
  REQUIRE(na == nb);
  for (const auto& [k, v] : fa) {
    INFO(k);
    CHECK(v == fb.at(k));
    if (v != fb.at(k) && std::getenv("GRANFLOW_TEST_DUMP")) {
      std::ofstream(std::string("/tmp/dumpA_") + fs::path(k).filename().string()) << v;
      std::ofstream(std::string("/tmp/dumpB_") + fs::path(k).filename().string()) << fb.at(k);
    }
  }
}

std::string campaign(const std::string& verb, const fs::path& scene, const fs::path& dir, const std::string& extra = "") {
  return "campaign " + verb + " " + scene.string() + " --set output.dir=" + dir.string() + extra;
}

}  // namespace

TEST_CASE("A campaign plan expands [[campaign.ar]] entries into named runs with seeds and warm-start chains", "[campaign]") {
  TempDir d;
  const auto scene = d.write("c.toml", std::string(kMicro) + R"(
[[campaign.ar]]
ar = 1.5
hstop_thickness_d = [4.0, 4.0]
hstop_theta_low_deg = 20.0
steady_theta_deg = [30.0, 32.0, 31.0]
steady_thickness_d = [5.0]
)");
  const app::CampaignPlan plan = app::planCampaign(scene, {"output.dir=" + (d / "o").string(), "campaign.replicas=2"});
  // AR 1: 1 h_stop + 2 angles x 2 seeds; AR 1.5: 2 h_stop (one H twice: two seeds) + 3 angles x 2 seeds.
  REQUIRE(plan.runs.size() == 5 + 8);
  const auto* twice = plan.find("hstop_ar1.50_H4.00_seed2");
  REQUIRE(twice);
  CHECK(plan.find("hstop_ar1.50_H4.00_seed1"));
  CHECK(std::count(twice->overrides.begin(), twice->overrides.end(), "hstop.theta_low_deg=20.0") == 1);
  // A chain per (H, seed) in descending theta: 32 -> 31 -> 30.
  const auto* r31 = plan.find("steady_ar1.50_theta31.00_H5.00_seed2_warm");
  REQUIRE(r31);
  CHECK(r31->parent == "steady_ar1.50_theta32.00_H5.00_seed2");
  CHECK(plan.find("steady_ar1.50_theta32.00_H5.00_seed2")->parent.empty());
  CHECK(plan.find("steady_ar1.50_theta30.00_H5.00_seed1_warm")->parent == "steady_ar1.50_theta31.00_H5.00_seed1_warm");
  // Each run's scene is the campaign's chute with its own AR, H, seed and angle.
  const app::Scene s = app::runScene(plan, *r31);
  CHECK(s.real("chute", "ar") == 1.5);
  CHECK(s.real("chute", "thickness_d") == 5.0);
  CHECK(s.integer("chute", "seed") == 2);
  CHECK(s.real("chute", "theta_deg") == 31.0);
  CHECK(s.text("output", "dir") == (d / "o" / "runs" / r31->id).string());
  for (const auto& r : plan.runs) {
    CHECK(r.particles > 0);
    CHECK(r.estimatedSteps > 0.0);
    CHECK(r.maximumSteps >= r.estimatedSteps);
    CHECK(r.spheres == (r.ar > 1.0 ? 2 * r.particles : r.particles));  // AR 1.5 rods have 2 spheres
  }

  // CPU-hours are thread-hours at a rate per thread: the same on 1 and 2 threads per run, whose
  // runs then take half the wall time (the plan's two chains on 2 jobs).
  const auto planText = [&](const char* threads) {
    std::ostringstream o;
    app::printPlan(app::planCampaign(scene, {"output.dir=" + (d / "o").string(), "campaign.replicas=2",
                                             std::string("campaign.threads_per_run=") + threads}),
                   2, o);
    return o.str();
  };
  const auto hours = [](const std::string& text, const std::string& before) {
    const auto at = text.find(before);
    REQUIRE(at != std::string::npos);
    std::size_t used = 0;
    const double v = std::stod(text.substr(at + before.size()), &used);
    const std::string unit = text.substr(at + before.size() + used, 4);
    return unit.rfind(" h", 0) == 0 ? v : unit.rfind(" min", 0) == 0 ? v / 60.0 : v / 3600.0;
  };
  const std::string one = planText("1"), two = planText("2");
  CHECK(hours(one, "estimated cost: ") == Approx(hours(two, "estimated cost: ")).epsilon(1e-9));
  CHECK(hours(two, "wall time with 2 jobs of 2 threads: ") ==
        Approx(0.5 * hours(one, "wall time with 2 jobs of 1 thread: ")).epsilon(0.01));

  // Bad plans name the key.
  auto fails = [&](const std::string& extra, const std::vector<std::string>& sets, const std::string& what) {
    const auto bad = d.write("bad.toml", std::string(kMicro) + extra);
    std::vector<std::string> o = sets;
    o.push_back("output.dir=" + (d / "o").string());
    CHECK_THROWS_WITH(app::planCampaign(bad, o), Catch::Contains(what));
  };
  fails("[[campaign.ar]]\nar = 1.0\nhstop_thickness_d = [5.0]\n", {}, "two [[campaign.ar]] entries");
  fails("", {"campaign.fit=true"}, "campaign.ar[0].hstop_thickness_d");
  fails("[[campaign.ar]]\nar = 2.0\nsteady_theta_deg = [30.0]\n", {}, "steady_thickness_d");
  fails("", {"campaign.warm_start=false", "campaign.ar[0].steady_theta_deg=[24.0, 24.001]"}, "two runs of the plan are both");
  fails("", {"campaign.ar[3].ar=1.2"}, "has 1 entries");
  fails("", {"campaign.ar.ar=1.2"}, "name the entry");
}

TEST_CASE("A micro campaign gives the same results serially, on 2 jobs, after SIGKILLs and by import", "[campaign][cli]") {
  TempDir d;
  const auto scene = d.write("micro.toml", kMicro);
  const fs::path serial = d / "serial", parallel = d / "parallel", killed = d / "killed", imported = d / "imported";

  const auto a = runGranflow(campaign("run", scene, serial));
  INFO(a.output);
  REQUIRE(a.status == 0);
  CHECK_THAT(a.output, Catch::Contains("3 to run"));
  // The chain: the 24 deg run started from the 27 deg run's final state; finished runs keep no checkpoints.
  CHECK_THAT(slurp(serial / "runs" / "steady_ar1.00_theta24.00_H4.00_seed1_warm" / "log.txt"),
             Catch::Contains("warm start from") && Catch::Contains("steady_ar1.00_theta27.00_H4.00_seed1/final"));
  for (const auto& run : fs::directory_iterator(serial / "runs")) {
    // Only a run that was not steady keeps its checkpoints (for --extend).
    CHECK(fs::exists(run.path() / "checkpoints") == (app::readOutcome(run.path())->result == "not_steady"));
    CHECK_FALSE(fs::exists(run.path() / "final"));  // no unfinished child needs it
  }
  const auto steady = app::readSteadyTable(serial / "steady.csv");
  const auto hstop = app::readHstopTable(serial / "hstop.csv");
  CHECK(steady.points.size() + hstop.points.size() <= 3);
  CHECK(hstop.points.size() == 1);

  const auto b = runGranflow(campaign("run", scene, parallel, " --jobs 2"));
  INFO(b.output);
  REQUIRE(b.status == 0);
  requireSameRuns(serial, parallel);
  CHECK(dataRows(serial / "steady.csv") == dataRows(parallel / "steady.csv"));
  // On 2 jobs the run left alone at the tail (or beside a worker waiting for the chain's parent)
  // takes the idle worker's core, and gives the same results.
  int lent = 0;
  for (const auto& run : fs::directory_iterator(parallel / "runs")) {
    lent += slurp(run.path() / "log.txt").find("threads: 2 (cores of idle workers)") != std::string::npos;
    CHECK(slurp(serial / "runs" / run.path().filename() / "log.txt").find("threads: ") == std::string::npos);
  }
  CHECK(lent >= 1);

  // SIGKILL at growing times until a run of the command finishes: the same results, each run
  // once, though every other process runs with 2 threads per run (a change of threads_per_run
  // is the scheduler's, not another campaign).
  int kills = 0;
  for (double t = 0.3;; t *= 1.6) {
    const auto k = runGranflowKilledAfter(campaign("run", scene, killed, kills % 2 ? " --set campaign.threads_per_run=2" : ""), t);
    if (k.status == 0) break;
    INFO(k.output);
    REQUIRE(k.status != 2);  // not refused
    ++kills;
    REQUIRE(t < 200.0);
  }
  CHECK(kills >= 2);
  requireSameRuns(serial, killed);
  for (const auto& run : fs::directory_iterator(killed / "runs")) {
    // CPU cost: wall time x threads, process by process (1 or 2 threads here). A process's
    // thread time also counts its start (the scene, the checkpoint read), which the protocol's
    // wall time does not: a little slack for it on top of 2 x wall.
    const auto o = app::readOutcome(run.path());
    REQUIRE(o);
    CHECK(o->threadSeconds >= o->wallSeconds * (1.0 - 1e-9));
    CHECK(o->threadSeconds <= o->wallSeconds * 2.0 * 1.05 + 0.1 * kills);
    CHECK_THAT(slurp(run.path() / "outcome.toml"), Catch::Contains("thread_s = "));
  }
  CHECK(dataRows(serial / "steady.csv") == dataRows(killed / "steady.csv"));
  CHECK(dataRows(serial / "hstop.csv") == dataRows(killed / "hstop.csv"));

  // The same command again runs nothing; status reads the files alone.
  const auto again = runGranflow(campaign("run", scene, serial));
  CHECK(again.status == 0);
  CHECK_THAT(again.output, Catch::Contains("3 finished, 0 to run"));
  const auto status = runGranflow("campaign status " + serial.string());
  CHECK(status.status == 0);
  CHECK_THAT(status.output, Catch::Contains("3 runs: ") && Catch::Contains(" 0 running, 0 interrupted, 0 pending") &&
                                Catch::Contains("no campaign process is running"));

  // A fresh directory imports the finished runs instead of running them.
  const auto c = runGranflow(campaign("run", scene, imported, " --import " + serial.string()));
  INFO(c.output);
  REQUIRE(c.status == 0);
  CHECK_THAT(c.output, Catch::Contains("imported 3 finished runs") && Catch::Contains("0 to run"));
  requireSameRuns(serial, imported);

  // Another scene in the same directory is refused.
  const auto other = runGranflow(campaign("run", scene, serial, " --set steady.max_tau=9"));
  CHECK(other.status == 2);
  CHECK_THAT(other.output, Catch::Contains("holds a campaign of another scene"));
}

TEST_CASE("A campaign records a failed run with its reason, runs the others, and holds a lock", "[campaign][cli]") {
  TempDir d;
  const auto scene = d.write("f.toml", std::string(kMicro) + R"(
[[campaign.ar]]
ar = 1.2
hstop_thickness_d = [3.0]
hstop_theta_low_deg = 40.0
hstop_theta_high_deg = 45.0
)");
  const fs::path dir = d / "o";
  const std::string args = campaign("run", scene, dir, " --set campaign.ar[0].steady_theta_deg=[] --set campaign.ar[0].steady_thickness_d=[]");
  fs::create_directories(dir);
  {
    // A campaign process holds the directory: a second one is refused, and nothing runs.
    const int fd = ::open((dir / "campaign.lock").c_str(), O_RDWR | O_CREAT, 0644);
    REQUIRE(fd >= 0);
    REQUIRE(::flock(fd, LOCK_EX) == 0);
    const auto busy = runGranflow(args);
    CHECK(busy.status == 2);
    CHECK_THAT(busy.output, Catch::Contains("another granflow campaign process is running"));
    CHECK_FALSE(fs::exists(dir / "runs"));
    ::close(fd);
  }
  const auto r = runGranflow(args);
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.output, Catch::Contains("1 done, 1 failed") && Catch::Contains("hstop.theta_low_deg"));
  const auto o = app::readOutcome(dir / "runs" / "hstop_ar1.20_H3.00_seed1");
  REQUIRE(o);
  CHECK(o->status == "failed");
  CHECK_THAT(o->reason, Catch::Contains("flows at the low end of the bracket"));
  CHECK(app::readOutcome(dir / "runs" / "hstop_ar1.00_H3.00_seed1")->status == "done");
  const auto status = runGranflow("campaign status " + dir.string());
  CHECK_THAT(status.output, Catch::Contains("1 done") && Catch::Contains("1 failed") && Catch::Contains("flows at the low end"));
  // A failed run is finished: it is not run again.
  CHECK_THAT(runGranflow(args).output, Catch::Contains("2 finished, 0 to run"));
}

TEST_CASE("A warm-start run whose parent left no final state fails with the reason instead of starting cold", "[campaign][cli]") {
  TempDir d;
  const auto scene = d.write("w.toml", kMicro);
  const fs::path dir = d / "o";
  const std::string args = campaign("run", scene, dir, " --set campaign.ar[0].hstop_thickness_d=[]");
  REQUIRE(runGranflow("--progress-interval 0.01 " + args).status == 0);
  // Each run's log has its progress lines (phase, time, rate, ETA, u, h, KE): at the shortest
  // interval, since the micro run's approach lasts about a tenth of a second.
  CHECK(std::regex_search(slurp(dir / "runs" / "steady_ar1.00_theta27.00_H4.00_seed1" / "log.txt"),
                          std::regex("Z approach: [0-9.e+-]+ of 8 tau .*u = [0-9.e+-]+ sqrt\\(gd\\), h = [0-9.e+-]+ d")));
  // Finished: the parent's final state was pruned. Rerunning the child alone has nothing to start from.
  const fs::path child = dir / "runs" / "steady_ar1.00_theta24.00_H4.00_seed1_warm";
  REQUIRE(app::readOutcome(child));
  fs::remove_all(child);
  const auto r = runGranflow(args);
  INFO(r.output);
  CHECK(r.status == 0);
  const auto o = app::readOutcome(child);
  REQUIRE(o);
  CHECK(o->status == "failed");
  CHECK_THAT(o->reason, Catch::Contains("warm-start parent steady_ar1.00_theta27.00_H4.00_seed1 left no final state") &&
                            Catch::Contains("it done: steady"));
  CHECK_FALSE(fs::exists(child / "steady_timeseries.csv"));  // nothing ran
}

TEST_CASE("The smoke campaign runs end to end to a calibration that runout accepts for its AR", "[campaign][cli][examples]") {
  TempDir d;
  const fs::path dir = d / "smoke";
  const auto r = runGranflow(campaign("run", fs::path(GRANFLOW_EXAMPLES_DIR) / "campaign_smoke.toml", dir, " --jobs 2"));
  INFO(r.output);
  REQUIRE(r.status == 0);
  const auto steady = app::readSteadyTable(dir / "steady.csv");
  const auto hstop = app::readHstopTable(dir / "hstop.csv");
  CHECK(hstop.points.size() == 8);
  CHECK(steady.points.size() == 6);
  REQUIRE(fs::exists(dir / "calibration.h5"));
  // Thin layers stop at steeper angles than thick ones (Eq. 1), even at smoke size.
  for (double ar : {1.0, 1.5}) {
    std::vector<std::pair<double, double>> pts;
    for (const auto& p : hstop.points)
      if (p.AR == ar) pts.emplace_back(p.H, p.thetaStopDeg);
    std::sort(pts.begin(), pts.end());
    CHECK(pts.front().second > pts.back().second);
  }
  // The figures in the style of the paper's Figs. 2 and 3 (drawn here when matplotlib is there).
  REQUIRE(fs::exists(dir / "table2_reference.csv"));
  const std::string python = GRANFLOW_PYTHON;
  if (std::system((python + " -c 'import matplotlib, numpy' > /dev/null 2>&1").c_str()) == 0) {
    const std::string draw = python + " " + GRANFLOW_SOURCE_DIR + "/scripts/figures/campaign_figures.py " + dir.string();
    CHECK(std::system(draw.c_str()) == 0);
    CHECK(fs::exists(dir / "campaign_fig3.png"));
    CHECK(fs::exists(dir / "campaign_fig2_ar1.00.png"));
    CHECK(fs::exists(dir / "campaign_fig2_ar1.50.png"));
  } else {
    WARN("python3-matplotlib missing: the campaign figures are not drawn");
  }
  // The calibration feeds a runout at its AR; another AR is refused by name.
  const std::string runout = "runout " + std::string(GRANFLOW_EXAMPLES_DIR) + "/runout_lab.toml --set numerics.cells=200 "
                             "--set output.figures=false --set calibration.source=" + (dir / "calibration.h5").string();
  const auto ok = runGranflow(runout + " --set material.ar=1.5 --set output.dir=" + (d / "r").string());
  INFO(ok.output);
  CHECK(ok.status == 0);
  const auto bad = runGranflow(runout + " --set material.ar=2.0 --set output.dir=" + (d / "b").string());
  CHECK(bad.status == 2);
  CHECK_THAT(bad.output, Catch::Contains("material.ar"));
  // One AR row (a campaign of one AR): accepted at that AR only.
  std::istringstream cal(slurp(dir / "calibration.csv"));
  std::string line, one;
  while (std::getline(cal, line))
    if (line.rfind("1.5,", 0) != 0) one += line + "\n";
  const auto single = d.write("one_row.csv", one);
  const std::string runout1 = "runout " + std::string(GRANFLOW_EXAMPLES_DIR) + "/runout_lab.toml --set numerics.cells=200 "
                              "--set output.figures=false --set calibration.source=" + single.string();
  const auto okOne = runGranflow(runout1 + " --set material.ar=1.0 --set output.dir=" + (d / "r1").string());
  INFO(okOne.output);
  CHECK(okOne.status == 0);
  const auto badOne = runGranflow(runout1 + " --set material.ar=1.2 --set output.dir=" + (d / "b1").string());
  CHECK(badOne.status == 2);
  CHECK_THAT(badOne.output, Catch::Contains("material.ar") && Catch::Contains("outside the calibrated range [1, 1]"));
}

TEST_CASE("campaign run --extend continues a run that was not steady by max_tau from its checkpoints", "[campaign][cli]") {
  TempDir d;
  const auto scene = d.write("e.toml", kMicro);
  const fs::path dir = d / "o";
  const std::string base = campaign("run", scene, dir, " --set campaign.ar[0].hstop_thickness_d=[] --set campaign.ar[0].steady_theta_deg=[27.0]");
  // 3.2 tau at theta cannot pass a 3 tau trend window test after the approach: not steady.
  const auto first = runGranflow(base + " --set steady.max_tau=3.2");
  INFO(first.output);
  REQUIRE(first.status == 0);
  const fs::path run = dir / "runs" / "steady_ar1.00_theta27.00_H4.00_seed1";
  const auto before = app::readOutcome(run);
  REQUIRE(before);
  REQUIRE(before->result == "not_steady");
  CHECK_FALSE(app::checkpointsNewestFirst(run / "checkpoints").empty());  // kept for --extend
  // A longer max_tau without --extend is refused with the hint; with it, the run goes on.
  const auto refused = runGranflow(base + " --set steady.max_tau=12");
  CHECK(refused.status == 2);
  CHECK_THAT(refused.output, Catch::Contains("add --extend"));
  const auto more = runGranflow(base + " --set steady.max_tau=12 --extend");
  INFO(more.output);
  REQUIRE(more.status == 0);
  CHECK_THAT(more.output, Catch::Contains("--extend: 1 run(s) that were not steady continue"));
  const auto after = app::readOutcome(run);
  REQUIRE(after);
  CHECK(after->steps > before->steps);
  CHECK_THAT(slurp(run / "log.txt"), Catch::Contains("resuming from"));
  // Only max_tau may change: another key with --extend is still another scene.
  const auto other = runGranflow(base + " --set steady.max_tau=20 --set steady.tolerance=0.3 --extend");
  CHECK(other.status == 2);
}

#ifdef GRANFLOW_TEST_MPIRUN
TEST_CASE("Under mpirun, 2 ranks give the local campaign's results, and a job killed at its time limit completes", "[campaign][cli][mpi]") {
  TempDir d;
  const auto scene = d.write("micro.toml", kMicro);
  const fs::path local = d / "local", ranks = d / "ranks", killed = d / "killed";
  // CI runs as root, and a 2-core machine has 2 slots; each rank runs one run on one thread.
  // Under the sanitizers, OpenMPI's own allocations at MPI_Finalize are reported as leaks from
  // components it has already unloaded (no name to suppress): leak checks are off for the ranks.
  const std::string noLeakCheck = "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 ";
  const std::string mpirun = std::string(GRANFLOW_TEST_MPIRUN) + " -n 2 --allow-run-as-root --oversubscribe --bind-to none ";
  const auto a = runGranflow(campaign("run", scene, local));
  REQUIRE(a.status == 0);
  const auto b = runGranflow(campaign("run", scene, ranks), noLeakCheck + mpirun);
  INFO(b.output);
  REQUIRE(b.status == 0);
  CHECK_THAT(b.output, Catch::Contains("(2 MPI ranks of 1 job(s) each)") && Catch::Contains(" on rank 1"));
  // One report: rank 0 writes the tables, the other rank only runs.
  CHECK(std::count(b.output.begin(), b.output.end(), '\n') < 20);
  requireSameRuns(local, ranks);
  CHECK(dataRows(local / "steady.csv") == dataRows(ranks / "steady.csv"));
  CHECK(dataRows(local / "hstop.csv") == dataRows(ranks / "hstop.csv"));

  // SIGTERM to mpirun (what a batch system sends at the time limit) at growing times: the same
  // command completes the campaign, with the same results.
  int kills = 0;
  for (double t = 0.4;; t *= 1.6) {
    const auto k = runGranflow(campaign("run", scene, killed), noLeakCheck + "timeout -s TERM " + std::to_string(t) + " " + mpirun);
    if (k.status == 0) break;
    ++kills;
    REQUIRE(t < 200.0);
  }
  CHECK(kills >= 1);
  requireSameRuns(local, killed);
  CHECK(dataRows(local / "steady.csv") == dataRows(killed / "steady.csv"));
}
#endif
