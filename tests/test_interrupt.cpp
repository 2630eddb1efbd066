// SIGTERM / SIGINT / SIGUSR1 stop a run cleanly: a DEM run writes a checkpoint at its next sample
// and exits 75 with no output, and --resume then gives the uninterrupted run's results bit for
// bit; a campaign stops every run the same way and the same command completes it; a runout,
// which keeps no checkpoint, stops with no output.
#include <catch2/catch.hpp>
#include <csignal>
#include <fstream>

#include "TestSupport.hpp"
#include "granflow/app/Campaign.hpp"
#include "granflow/app/Interrupt.hpp"

using namespace granflow;
using namespace granflow::test;
namespace fs = std::filesystem;

namespace {

// Runs `granflow args` in the background, sends `signal` once `trigger` exists, or once the
// run's output contains `text` (a progress line: the run is under way, however fast the host),
// and returns its status and output. The wait ends if the run ends first (the test then fails
// on its status instead of hanging).
CommandResult signalled(const std::string& args, const std::string& signal, const fs::path& trigger, const std::string& text = "") {
  const TempDir tmp;
  const std::string out = (tmp / "out.txt").string();
  const std::string ready = trigger.empty() ? "grep -q '" + text + "' '" + out + "'" : "[ -e '" + trigger.string() + "' ]";
  const std::string wait = "while kill -0 $p 2>/dev/null && ! " + ready + "; do sleep 0.01; done";
  const std::string script = std::string(GRANFLOW_BINARY) + " " + args + " > '" + out + "' 2>&1 & p=$!; " + wait +
                             "; kill -" + signal + " $p; wait $p; exit $?";
  const int raw = std::system(script.c_str());  // /bin/sh
  CommandResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream in(tmp / "out.txt");
  r.output.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return r;
}

const char* kSteady = R"(
[chute]
thickness_d = 6.0
length_d = 8.0
width_d = 4.0
theta_deg = 26.0
checkpoint_interval_tau = 5.0
[contact]
preset = "smoke"
[steady]
max_tau = 40.0
[output]
figures = false
)";

}  // namespace

TEST_CASE("SIGTERM stops a steady run with a checkpoint and no output, and --resume finishes it bit for bit", "[interrupt][cli][dem]") {
  TempDir d;
  const auto scene = d.write("s.toml", kSteady);
  const auto ref = runGranflow("steady " + scene.string() + " --set output.dir=" + (d / "ref").string());
  REQUIRE(ref.status == 0);
  const fs::path dir = d / "run";
  const std::string args = "steady " + scene.string() + " --set output.dir=" + dir.string();
  // Once the settled bed's checkpoint exists, the run is in its approach.
  const auto r = signalled(args, "TERM", dir / "checkpoints" / "checkpoint_0.h5");
  INFO(r.output);
  REQUIRE(r.status == 75);
  CHECK_THAT(r.output, Catch::Contains("interrupted by SIGTERM: stopped at t = ") && Catch::Contains("with a checkpoint") &&
                           Catch::Contains("--resume"));
  CHECK_FALSE(fs::exists(dir / "steady_timeseries.csv"));
  CHECK_FALSE(fs::exists(dir / "steady.h5"));
  const auto resumed = runGranflow(args + " --resume");
  INFO(resumed.output);
  REQUIRE(resumed.status == 0);
  CHECK(dataRows(dir / "steady_timeseries.csv") == dataRows(d / "ref" / "steady_timeseries.csv"));
  CHECK(dataRows(dir / "steady.csv") == dataRows(d / "ref" / "steady.csv"));

  // Without checkpoints there is nothing to resume from, and it says so.
  const auto off = signalled("--progress-interval 0.05 " + args + " --set chute.checkpoint_interval_tau=0 --set output.dir=" + (d / "off").string(),
                             "USR1", "", "approach: ");
  INFO(off.output);
  CHECK(off.status == 75);
  CHECK_THAT(off.output, Catch::Contains("interrupted by SIGUSR1") && Catch::Contains("nothing to resume from"));
  CHECK(isEmptyDir(d / "off"));
}

TEST_CASE("SIGINT stops a runout with no output", "[interrupt][cli][runout]") {
  TempDir d;
  const auto r = signalled("--progress-interval 0.05 runout " + std::string(GRANFLOW_EXAMPLES_DIR) + "/runout_lab.toml --set numerics.cells=16000 "
                           "--set output.figures=false --set output.dir=" + (d / "r").string(), "INT", "", "sim s/s");
  INFO(r.output);
  CHECK(r.status == 75);
  CHECK_THAT(r.output, Catch::Contains("interrupted by SIGINT: the runout stopped at t = ") && Catch::Contains("run it again"));
  CHECK(isEmptyDir(d / "r"));
}

TEST_CASE("SIGTERM stops a campaign's runs with checkpoints, and the same command completes it", "[interrupt][cli][campaign]") {
  TempDir d;
  const auto scene = d.write("c.toml", std::string(kSteady) + R"(
[campaign]
fit = false
warm_start = true
[[campaign.ar]]
ar = 1.0
steady_theta_deg = [24.0, 26.0]
steady_thickness_d = [6.0]
)");
  const std::string base = "campaign run " + scene.string() + " --set output.dir=";
  REQUIRE(runGranflow(base + (d / "ref").string()).status == 0);
  const fs::path dir = d / "c";
  const fs::path first = dir / "runs" / "steady_ar1.00_theta26.00_H6.00_seed1";
  const auto r = signalled(base + dir.string(), "TERM", first / "checkpoints" / "checkpoint_0.h5");
  INFO(r.output);
  REQUIRE(r.status == 75);
  CHECK_THAT(r.output, Catch::Contains("the campaign stopped with 0 of 2 runs finished"));
  CHECK_FALSE(app::readOutcome(first));  // unfinished, not failed
  CHECK_THAT(slurp(first / "log.txt"), Catch::Contains("interrupted by SIGTERM: stopped at t = "));
  CHECK_FALSE(fs::exists(dir / "steady.csv"));
  const auto again = runGranflow(base + dir.string());
  INFO(again.output);
  REQUIRE(again.status == 0);
  CHECK_THAT(again.output, Catch::Contains("start steady_ar1.00_theta26.00_H6.00_seed1 (resuming)"));
  CHECK(dataRows(dir / "steady.csv") == dataRows(d / "ref" / "steady.csv"));
  for (const char* run : {"steady_ar1.00_theta26.00_H6.00_seed1", "steady_ar1.00_theta24.00_H6.00_seed1_warm"})
    CHECK(dataRows(dir / "runs" / run / "steady_timeseries.csv") == dataRows(d / "ref" / "runs" / run / "steady_timeseries.csv"));
}

TEST_CASE("A signal repeated within 1 s is one request: the run still stops cleanly", "[interrupt]") {
  // `timeout` and batch systems signal the process and then its process group; before the
  // repeat window, a handler that had run between the two deliveries let the second one kill the
  // run (no message, files left), as the 20 000-cell runout of test_cli.cpp showed on two free
  // cores. raise() runs the handler at once, so the second delivery here always finds the first
  // handled. Without the window it would end this process.
  struct sigaction saved[3];
  const int signals[3] = {SIGINT, SIGTERM, SIGUSR1};
  for (int k = 0; k < 3; ++k) sigaction(signals[k], nullptr, &saved[k]);
  app::installInterruptHandlers();
  std::raise(SIGUSR1);
  std::raise(SIGUSR1);
  CHECK(app::interruptSignal() == SIGUSR1);
  app::requestInterrupt(0);
  for (int k = 0; k < 3; ++k) sigaction(signals[k], &saved[k], nullptr);
}
