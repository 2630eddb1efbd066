// End-to-end runs of the granflow binary: exit codes, messages, and that a failed run writes
// nothing.
#include <sys/stat.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <regex>

#include "LayoutCheck.hpp"
#include "TestSupport.hpp"

using namespace granflow::test;
namespace fs = std::filesystem;

TEST_CASE("granflow friction prints mu_b and the branch", "[cli]") {
  const auto r = runGranflow("friction --ar 1.5 --h 10 --fr 0.5 --beta-source rows");
  REQUIRE(r.status == 0);
  // Fr = 0.5 >= beta = 0.411: dynamic branch of Eq. 7 with Table 2's AR 1.5 row.
  CHECK_THAT(r.output, Catch::Contains("branch    dynamic"));
  const double t1 = std::tan(26.20 * M_PI / 180), t2 = std::tan(40.80 * M_PI / 180);
  const double mu = t1 + (t2 - t1) / (0.411 * 10 / (2.71 * 0.5) + 1);
  char expect[64];
  std::snprintf(expect, sizeof expect, "mu_b      %.9f", mu);
  CHECK_THAT(r.output, Catch::Contains(std::string(expect).substr(0, 19)));
  const auto bad = runGranflow("friction --ar 3.5 --h 10 --fr 0.5");
  CHECK(bad.status == 2);
  CHECK_THAT(bad.output, Catch::Contains("outside the calibrated range [1, 3]"));
}

TEST_CASE("granflow --help lists options with units", "[cli]") {
  const auto r = runGranflow("friction --help");
  CHECK(r.status == 0);
  CHECK_THAT(r.output, Catch::Contains("[d]") && Catch::Contains("[m/s^2]"));
}

TEST_CASE("synth -> fit recovers the calibration it was drawn from", "[cli][fit]") {
  TempDir d;
  REQUIRE(runGranflow("synth --seed 3 --out " + (d / "campaign").string()).status == 0);
  const auto r = runGranflow("fit --no-figures --steady " + (d / "campaign/steady.csv").string() +
                             " --hstop " + (d / "campaign/hstop.csv").string() + " --out " + (d / "fit").string());
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.output, Catch::Contains("A0 = 1.4"));
  checkAgainstLayout(d / "fit" / "calibration.h5", granflow::app::calibrationFitLayout(), {"with a sigmoid"});
  // A fit of synth's tables says so wherever the calibration's source is recorded.
  CHECK_THAT(slurp(d / "fit" / "calibration.csv"), Catch::Contains("fit of SYNTHETIC data"));
  CHECK_THAT(granflow::app::Hdf5Reader(d / "fit" / "calibration.h5").stringAttribute("/calibration", "source"),
             Catch::Contains("SYNTHETIC"));
  for (const char* f : {"calibration.csv", "sigmoid.csv", "calibration.h5", "steady_points.csv"})
    CHECK(std::filesystem::exists(d / "fit" / f));
  // The fitted calibration is usable as a friction law source.
  const auto fr = runGranflow("friction --ar 1.5 --h 10 --fr 0.5 --calibration " + (d / "fit/calibration.h5").string());
  CHECK(fr.status == 0);
}

TEST_CASE("A malformed campaign is refused and nothing is written", "[cli][fit]") {
  TempDir d;
  const auto hstop = d.write("h.csv", "AR,H,theta_stop_deg\n1,2,30\n1,5,25\n1,10,22\n1,20,21\n1.5,5,30\n1.5,10,28\n");
  const auto steady = d.write("s.csv", "AR,theta_deg,H,h,u\n1,25,20,20,3\n1,26,20,20,4\n1,24,20,20,2\n1.5,31,20,20,3\n1.5,32,20,20,4\n1.5,33,20,20,5\n");
  const auto out = d / "fit";
  const auto r = runGranflow("fit --steady " + steady.string() + " --hstop " + hstop.string() + " --out " + out.string());
  CHECK(r.status == 2);
  CHECK_THAT(r.output, Catch::Contains("h.csv: AR 1.5 has 2 h_stop row(s) (6, 7), too few to fit (need at least 4)"));
  CHECK(isEmptyDir(out));
  const auto nan = d.write("n.csv", "AR,theta_deg,H,h,u\n1,25,20,nan,3\n");
  const auto r2 = runGranflow("fit --steady " + nan.string() + " --hstop " + hstop.string() + " --out " + out.string());
  CHECK(r2.status == 2);
  CHECK_THAT(r2.output, Catch::Contains("n.csv:2"));
  CHECK(isEmptyDir(out));
}

TEST_CASE("Scene errors from the command line exit 2 with the location", "[cli][scene]") {
  TempDir d;
  const auto s = d.write("s.toml", "[material]\nar = 0.5\n");
  const auto r = runGranflow("calibration " + s.string() + " --set output.dir=" + (d / "o").string());
  CHECK(r.status == 2);
  CHECK_THAT(r.output, Catch::Contains(s.string() + ":2") && Catch::Contains("material.ar"));
  CHECK(isEmptyDir(d / "o"));
}

TEST_CASE("A figure script that hangs is abandoned with a warning and the data are written", "[cli][figures]") {
  TempDir d;
  const std::string python = GRANFLOW_PYTHON;
  if (std::system((python + " -c 'import matplotlib' > /dev/null 2>&1").c_str()) != 0) {
    WARN("python3-matplotlib missing: the figure timeout is not exercised");
    return;
  }
  fs::create_directories(d / "scripts");
  std::ofstream(d / "scripts" / "calibration_figures.py") << "import time\ntime.sleep(120)\n";
  const auto start = std::chrono::steady_clock::now();
  const auto r = runGranflow("calibration --set output.dir=" + (d / "p").string(),
                             "GRANFLOW_SCRIPTS_DIR=" + (d / "scripts").string() + " GRANFLOW_FIGURE_TIMEOUT=1 ");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  CHECK(r.status == 0);
  CHECK_THAT(r.output, Catch::Contains("did not finish within 1 s and was abandoned") && Catch::Contains("data files are written"));
  CHECK(fs::exists(d / "p" / "mu_map.csv"));
  checkAgainstLayout(d / "p" / "calibration.h5", granflow::app::calibrationReportLayout(), {"with a sigmoid"});
  CHECK(seconds < 60.0);
}

TEST_CASE("Without matplotlib granflow warns and still writes the data", "[cli][figures]") {
  TempDir d;
  // Point the figure interpreter at a python that cannot exist.
  const std::string cmd = "GRANFLOW_PYTHON=/nonexistent/python3 " + std::string(GRANFLOW_BINARY) +
                          " calibration --set output.dir=" + (d / "p").string() + " > " + (d / "log").string() + " 2>&1";
  const int raw = std::system(cmd.c_str());
  CHECK(WIFEXITED(raw));
  CHECK(WEXITSTATUS(raw) == 0);
  std::ifstream in(d / "log");
  const std::string log((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK_THAT(log, Catch::Contains("warning: no figures") && Catch::Contains("data files are written"));
  CHECK(std::filesystem::exists(d / "p" / "mu_map.csv"));
  CHECK_FALSE(std::filesystem::exists(d / "p" / "mu_map.png"));
}

TEST_CASE("An interpreter without matplotlib gets the same warning from the figure script itself", "[cli][figures]") {
  TempDir d;
  // The configured python without its site packages: it runs, but cannot import matplotlib or
  // numpy, so figlib exits with its missing-libraries status and no figure is drawn.
  const fs::path wrapper = d / "python-without-site";
  std::ofstream(wrapper) << "#!/bin/sh\nexec " << GRANFLOW_PYTHON << " -S \"$@\"\n";
  fs::permissions(wrapper, fs::perms::owner_all);
  const auto r = runGranflow("calibration --set output.dir=" + (d / "p").string(), "GRANFLOW_PYTHON=" + wrapper.string() + " ");
  INFO(r.output);
  CHECK(r.status == 0);
  CHECK_THAT(r.output, Catch::Contains("cannot import matplotlib or numpy") && Catch::Contains("data files are written"));
  CHECK(fs::exists(d / "p" / "mu_map.csv"));
  CHECK_FALSE(fs::exists(d / "p" / "mu_map.png"));
}

TEST_CASE("granflow dem runs a smoke-size chute end to end", "[cli][dem]") {
  TempDir d;
  const auto r = runGranflow("dem --set chute.length_d=6 --set chute.width_d=4 --set chute.thickness_d=3"
                             " --set contact.preset=fast --set chute.settle_max_tau=15 --set chute.accelerate_time_tau=1"
                             " --set chute.t_end_tau=2 --set chute.theta_deg=28 --set output.dir=" + (d / "o").string());
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.output, Catch::Contains("settled: H =") && Catch::Contains("atom-steps/s"));
  checkAgainstLayout(d / "o" / "dem.h5", granflow::app::demLayout(), {});
  CHECK(std::filesystem::exists(d / "o" / "timeseries.csv"));
  CHECK(std::filesystem::exists(d / "o" / "dem.h5"));
  const auto bad = runGranflow("dem --set contact.dt_tau=0.01 --set output.dir=" + (d / "p").string());
  CHECK(bad.status == 2);
  CHECK_THAT(bad.output, Catch::Contains("contact.dt_tau") && Catch::Contains("use dt <="));
  CHECK(isEmptyDir(d / "p"));
  // A fresh run in a directory with an earlier run's checkpoints would overwrite them (or, failing,
  // delete them): refused, and the checkpoints stay.
  const std::string withCheckpoints = "dem --set chute.length_d=6 --set chute.width_d=4 --set chute.thickness_d=3 --set contact.preset=fast "
                                      "--set chute.settle_max_tau=15 --set chute.accelerate_time_tau=1 --set chute.t_end_tau=2 "
                                      "--set chute.checkpoint_interval_tau=1 --set output.dir=" + (d / "k").string();
  REQUIRE(runGranflow(withCheckpoints).status == 0);
  const auto kept = std::distance(fs::directory_iterator(d / "k" / "checkpoints"), fs::directory_iterator());
  const auto again = runGranflow(withCheckpoints + " --set chute.theta_deg=30");
  CHECK(again.status == 2);
  CHECK_THAT(again.output, Catch::Contains("checkpoint(s) of an earlier run") && Catch::Contains("--resume"));
  CHECK(std::distance(fs::directory_iterator(d / "k" / "checkpoints"), fs::directory_iterator()) == kept);
  // A step far below the contact time would run for days: refused with the range that works.
  const auto tiny = runGranflow("dem --set contact.dt_tau=1e-20 --set output.dir=" + (d / "t").string());
  CHECK(tiny.status == 2);
  CHECK_THAT(tiny.output, Catch::Contains("contact.dt_tau: 1e-20 tau is below t_c/2000") && Catch::Contains("allowed: ["));
  CHECK(isEmptyDir(d / "t"));
}

TEST_CASE("Long runs print a time-stamped progress line at the set interval when not on a terminal", "[cli][progress]") {
  TempDir d;
  auto lines = [](const std::string& text, const std::regex& line) {
    return std::distance(std::sregex_iterator(text.begin(), text.end(), line), std::sregex_iterator());
  };
  const std::string stamp = "\\d{4}-\\d\\d-\\d\\dT\\d\\d:\\d\\d:\\d\\dZ ";
  // 10^4 cells: about a second here since the 1-D solver works on the wet cells only (at 3000
  // cells the run took 0.2 s and could finish between two progress lines).
  const std::string runout = "runout " + std::string(GRANFLOW_EXAMPLES_DIR) + "/runout_lab.toml --set numerics.cells=10000 --set output.figures=false";
  const auto r = runGranflow("--progress-interval 0.05 " + runout + " --set output.dir=" + (d / "r").string());
  REQUIRE(r.status == 0);
  const std::regex runoutLine(stamp + "runout: [0-9.e+-]+ of 60 sim s \\([0-9.]+ %\\), [0-9.e+-]+ sim s/s, ETA [0-9]+ s; front s = [0-9.e+-]+ m, "
                              "volume [0-9.e+-]+ % of the release");
  CHECK(lines(r.output, runoutLine) >= 2);
  // At the default 30 s this run of a second or two prints none, and its report is unchanged.
  const auto quiet = runGranflow(runout + " --set output.dir=" + (d / "q").string());
  REQUIRE(quiet.status == 0);
  CHECK(lines(quiet.output, runoutLine) == 0);
  // DEM phases report u, h and KE (at the shortest interval: the run takes ~0.4 s, five lines at 0.05 s).
  const auto dem = runGranflow("--progress-interval 0.01 dem --set chute.length_d=6 --set chute.width_d=4 --set chute.thickness_d=3"
                               " --set contact.preset=smoke --set chute.t_end_tau=10 --set output.figures=false --set output.dir=" +
                               (d / "o").string());
  REQUIRE(dem.status == 0);
  CHECK(lines(dem.output, std::regex(stamp + "(pluviation|acceleration|flow): [0-9.e+-]+ of [0-9.e+-]+ tau .*; u = [0-9.e+-]+ sqrt\\(gd\\), "
                                             "h = [0-9.e+-]+ d, KE = [0-9.e+-]+ m g d per particle")) >= 2);
  const auto bad = runGranflow("--progress-interval 0 " + runout + " --set output.dir=" + (d / "b").string());
  CHECK(bad.status == 2);
  CHECK_THAT(bad.output, Catch::Contains("--progress-interval"));
  CHECK(isEmptyDir(d / "b"));
}

TEST_CASE("Misuse is refused by name: unread sections, non-regular files, values no run can use", "[cli][scene]") {
  TempDir d;
  const std::string examples = GRANFLOW_EXAMPLES_DIR;
  // A runout scene given to a DEM command, a chute key to runout, a campaign scene to steady.
  const auto dem = runGranflow("dem " + examples + "/runout_lab.toml --set output.dir=" + (d / "a").string());
  CHECK(dem.status == 2);
  CHECK_THAT(dem.output, Catch::Contains("runout_lab.toml:") && Catch::Contains("is not read by this command") &&
                             Catch::Contains("granflow runout, compare"));
  CHECK(isEmptyDir(d / "a"));
  const auto runout = runGranflow("runout --set chute.theta_deg=20 --set output.dir=" + (d / "b").string());
  CHECK(runout.status == 2);
  CHECK_THAT(runout.output, Catch::Contains("--set chute.theta_deg=20: section [chute] is not read by this command"));
  const auto steady = runGranflow("steady " + examples + "/campaign_smoke.toml --set output.dir=" + (d / "c").string());
  CHECK(steady.status == 2);
  CHECK_THAT(steady.output, Catch::Contains("section [campaign] is not read") && Catch::Contains("granflow campaign"));
  // A FIFO as a scene or a table is refused at once instead of waiting for a writer.
  const fs::path fifo = d / "fifo";
  REQUIRE(::mkfifo(fifo.c_str(), 0644) == 0);
  for (const std::string& args : {"dem " + fifo.string(), "fit --steady " + fifo.string() + " --hstop " + fifo.string() + " --out " + (d / "f").string()}) {
    const auto r = runGranflow(args, "timeout 20 ");
    CHECK(r.status == 2);
    CHECK_THAT(r.output, Catch::Contains("not a regular file (a FIFO"));
  }
  const auto dir = runGranflow("runout --set calibration.source=" + d.path().string() + " --set output.dir=" + (d / "g").string());
  CHECK(dir.status == 2);
  CHECK_THAT(dir.output, Catch::Contains("not a regular file (a directory)"));
  // Command-line values out of what any run can use.
  CHECK(runGranflow("friction --h inf --fr 0.5").status == 2);
  CHECK(runGranflow("friction --h 10 --fr inf").status == 2);
  CHECK(runGranflow("synth --seed -1 --out " + (d / "s").string()).status == 2);
  CHECK(isEmptyDir(d / "s"));
  const auto empty = runGranflow("runout --set output.dir=");
  CHECK(empty.status == 2);
  CHECK_THAT(empty.output, Catch::Contains("output.dir must not be empty"));
  const auto twice = runGranflow("compare --set compare.ar_list=[1.0,1.5,1.0] --set output.dir=" + (d / "t").string());
  CHECK(twice.status == 2);
  CHECK_THAT(twice.output, Catch::Contains("compare.ar_list: AR 1.000000 is listed twice"));
  CHECK(isEmptyDir(d / "t"));
  const auto from = runGranflow("steady --from '' --set output.dir=" + (d / "h").string());
  CHECK(from.status == 2);
  CHECK_THAT(from.output, Catch::Contains("--from"));
}

TEST_CASE("Every long command writes log.txt with the command, the resolved scene, the report and its progress lines", "[cli][progress]") {
  TempDir d;
  auto count = [](const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
  };
  // The approach of this smoke run lasts about 0.1 s of wall time on the 2026-12-22 host (4 tau):
  // progress lines at the shortest interval, and 6 d so that it does not stop instead.
  const std::string steady = "--progress-interval 0.01 steady --set chute.length_d=6 --set chute.width_d=3 --set chute.thickness_d=6 "
                             "--set contact.preset=smoke --set chute.checkpoint_interval_tau=2 --set output.figures=false --set output.dir=" +
                             (d / "s").string();
  REQUIRE(runGranflow(steady).status == 0);
  const std::string log = slurp(d / "s" / "log.txt");
  CHECK_THAT(log, Catch::Contains("granflow v0.1.0") && Catch::Contains(" steady --set chute.length_d=6") &&
                      Catch::Contains("-- resolved scene --\n[chute]") && Catch::Contains("preset = 'smoke'") &&
                      Catch::Contains("steady: ") && Catch::Contains("settled: H = ") && Catch::Contains("wrote ") &&
                      Catch::Contains("Z approach: "));
  // Appended to on --resume.
  REQUIRE(runGranflow(steady + " --resume").status == 0);
  const std::string twice = slurp(d / "s" / "log.txt");
  CHECK(count(twice, "-- resolved scene --") == 2);
  CHECK_THAT(twice, Catch::Contains("resuming from "));
  // A runout and a campaign have one too; a scene that does not validate leaves none.
  REQUIRE(runGranflow("runout --set output.figures=false --set output.dir=" + (d / "r").string()).status == 0);
  CHECK_THAT(slurp(d / "r" / "log.txt"), Catch::Contains("[release]") && Catch::Contains("runout distance"));
  const auto bad = runGranflow("runout --set release.center_m=99 --set output.dir=" + (d / "b").string());
  CHECK(bad.status == 2);
  CHECK(isEmptyDir(d / "b"));
}

TEST_CASE("Runs no machine could finish are refused by the key that sets them, and long ones print their cost first", "[cli][scene]") {
  TempDir d;
  const std::string examples = GRANFLOW_EXAMPLES_DIR;
  struct Refusal {
    std::string args, message;
  };
  const std::vector<Refusal> refusals = {
      // 2.2e7 spheres: refused before the chute takes its memory.
      {"dem --set chute.length_d=10000 --set chute.width_d=100", "chute.length_d: this chute would hold 2.2e+07 spheres"},
      {"dem --set chute.t_end_tau=1e8", "chute.t_end_tau: the run would take about 5.1e+04 CPU-hours"},
      {"steady --set steady.max_tau=1e8", "steady.max_tau: the run would take about"},
      // Doubles cannot bisect an angle to 1e-300 deg: the bisection would never close.
      {"hstop " + examples + "/chute_hstop.toml --set hstop.resolution_deg=1e-300", "allowed: [1e-06, 10] deg"},
      {"runout --set run.output_interval_s=1e-6", "run.output_interval_s: 1e-06 s would keep 6e+07 snapshots"},
      // SUNDIALS cannot step to an end this close to the start (it failed with flag -22).
      {"runout --set run.t_end_s=1e-300", "run.t_end_s: 1e-300 is out of range (allowed: [0.0001, 100000000] s)"},
      {"runout --set numerics.cells=2000000 --set run.output_interval_s=100", "numerics.cells: 2e+06 cells would take up to"},
      {"compare --set numerics.cells=2000000 --set run.output_interval_s=100", "numerics.cells: 2e+06 cells would take up to"},
  };
  int k = 0;
  for (const auto& r : refusals) {
    const fs::path out = d / std::to_string(k++);
    const auto run = runGranflow(r.args + " --set output.dir=" + out.string());
    INFO(r.args << "\n" << run.output);
    CHECK(run.status == 2);
    CHECK_THAT(run.output, Catch::Contains(r.message));
    CHECK(isEmptyDir(out));
  }
  // A DEM run says what it will cost before it starts.
  const auto dem = runGranflow("dem --set contact.preset=smoke --set chute.length_d=6 --set chute.width_d=4 --set chute.thickness_d=3"
                               " --set chute.settle_max_tau=5 --set chute.t_end_tau=1 --set output.figures=false --set output.dir=" +
                               (d / "dem").string());
  CHECK(dem.status == 0);
  CHECK_THAT(dem.output, Catch::Contains("estimated cost: 79 spheres x ") && Catch::Contains("CPU-h at the smoke preset's 1.1e+07"));
  // So does a runout whose bound reaches minutes (SIGTERM then stops it; nothing is kept).
  const auto runout = runGranflow("runout --set numerics.cells=20000 --set output.dir=" + (d / "r").string(), "timeout -s TERM 20 ");
  CHECK_THAT(runout.output, Catch::Contains("estimated cost: 2e+04 cells x up to"));
  CHECK(isEmptyDir(d / "r"));
}

TEST_CASE("The chute's size is known before it is built", "[dem]") {
  for (const double ar : {1.0, 1.5, 3.0}) {
    granflow::dem::ChuteSpec spec;
    spec.aspectRatio = ar;
    spec.H = 8.0;
    const granflow::dem::ChuteSize size = granflow::dem::chuteSize(spec);
    const granflow::dem::Chute chute = granflow::dem::buildChute(spec);
    CHECK(size.flowing == chute.flowing());
    CHECK(size.base == chute.baseCount);
    CHECK(size.spheres == chute.particles.size() - chute.baseCount);
  }
}
