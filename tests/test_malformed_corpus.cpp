// Malformed input, many at once: each text reader (scene TOML with --set, steady and h_stop
// tables, calibration CSV) is fed deterministic mutations of good files - bytes flipped, cut,
// duplicated, control characters and syntax inserted. Every one must either read or be refused
// with an InputError; any other exception (or a crash, which ends the test run) is a defect.
#include <catch2/catch.hpp>

#include <filesystem>
#include <functional>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "TestSupport.hpp"
#include "granflow/app/CalibrationIO.hpp"
#include "granflow/app/ContractTables.hpp"
#include "granflow/app/InputError.hpp"
#include "granflow/app/Scene.hpp"

using namespace granflow;
using granflow::test::TempDir;

namespace {

std::string mutate(std::string s, std::mt19937_64& rng) {
  static const std::string inserts[] = {std::string(1, '\0'), "\n", "\r", "\t", "\"", "'", "[", "]", "[[", "=", ",", ",,", "-", "e",
                                        "e999", "9", "nan", "inf", "#", "0x", "1e-320", "\xff", "[chute]\n", "=\n", "\"\"\"", "{"};
  std::uniform_int_distribution<int> kind(0, 4);
  const int edits = 1 + static_cast<int>(rng() % 3);
  for (int e = 0; e < edits && !s.empty(); ++e) {
    const std::size_t at = rng() % s.size();
    switch (kind(rng)) {
      case 0: s[at] = static_cast<char>(rng() % 256); break;                         // a flipped byte
      case 1: s.erase(at, 1 + rng() % 12); break;                                      // a cut
      case 2: s.insert(at, inserts[rng() % std::size(inserts)]); break;                // syntax, control bytes
      case 3: s.insert(at, s.substr(at, 1 + rng() % 40)); break;                       // a repeat
      default: s.resize(at); break;                                                     // truncated
    }
  }
  return s;
}

/// Feeds `count` mutations of `good` to `read`; returns how many were refused (the rest read).
int feed(const std::string& good, const std::filesystem::path& file, int count, unsigned seed,
         const std::function<void(const std::filesystem::path&)>& read) {
  std::mt19937_64 rng(seed);
  int refused = 0;
  for (int k = 0; k < count; ++k) {
    const std::string bad = mutate(good, rng);
    std::ofstream(file, std::ios::binary | std::ios::trunc) << bad;
    try {
      read(file);
    } catch (const app::InputError& e) {
      ++refused;
      CHECK(std::string(e.what()).size() > 10);  // a message, not an empty one
    } catch (const std::exception& e) {
      INFO("mutation " << k << " of " << file.filename() << ":\n" << app::printable(bad));
      FAIL("not an InputError: " << e.what());
    }
  }
  return refused;
}

}  // namespace

TEST_CASE("Mutated scenes, tables and calibrations are read or refused, never crash", "[input][corpus]") {
  TempDir d;
  const std::filesystem::path src = GRANFLOW_SOURCE_DIR;
  std::vector<std::string> all;
  for (const auto& s : app::sceneSchema()) all.push_back(s.name);
  int refused = 0, fed = 0;
  for (const auto& entry : std::filesystem::directory_iterator(src / "examples")) {
    if (entry.path().extension() != ".toml") continue;
    refused += feed(test::slurp(entry.path()), d / "scene.toml", 500, 1, [&](const auto& f) {
      (void)app::Scene::load(f, all, {"output.dir=out"});
    });
    fed += 500;
  }
  const auto steady = test::slurp(src / "docs/validation/campaign_ar1/runs/steady_ar1.00_theta27.00_H10.00_seed1/steady.csv");
  refused += feed(steady, d / "steady.csv", 1500, 2, [](const auto& f) { (void)app::readSteadyTable(f); });
  refused += feed("AR,H,theta_stop_deg,theta_stop_err\n1,4,25.09,0.03\n1,10,22.5,0.5\n1,20,21.0,0.25\n", d / "hstop.csv", 1500, 3,
                  [](const auto& f) { (void)app::readHstopTable(f); });
  fed += 3000;
  {
    // The embedded calibration, as the CSV granflow writes.
    const auto cal = test::runGranflow("calibration --set output.figures=false --set output.dir=" + (d / "cal").string());
    REQUIRE(cal.status == 0);
    refused += feed(test::slurp(d / "cal" / "calibration.csv"), d / "calibration.csv", 1500, 4,
                    [](const auto& f) { (void)app::readCalibration(f); });
    fed += 1500;
  }
  // Most mutations must be caught (a mutation in a comment or a digit may still read).
  CHECK(refused > fed / 3);
  // --set values, mutated the same way.
  std::mt19937_64 rng(5);
  for (int k = 0; k < 2000; ++k) {
    const std::string set = mutate("run.t_end_s=12.5", rng);
    try {
      (void)app::Scene::load({}, all, {set});
    } catch (const app::InputError&) {
    } catch (const std::exception& e) {
      INFO(app::printable(set));
      FAIL("not an InputError: " << e.what());
    }
  }
}
