// An engine on any checkpoint's state (CheckpointEngine.hpp) continues its run's trajectory bit
// for bit, with the run's contact law, dt and the gravity of its phase; `granflow bench dem
// --from` times it.
#include <catch2/catch.hpp>

#include "TestSupport.hpp"
#include "granflow/app/CheckpointEngine.hpp"
#include "granflow/app/CsvTable.hpp"
#include "granflow/app/DemCheckpoint.hpp"
#include "granflow/app/InputError.hpp"
#include "granflow/dem/Chute.hpp"

using namespace granflow;
using namespace granflow::test;
namespace fs = std::filesystem;

namespace {

const std::string kChute =
    " --set contact.preset=smoke --set chute.length_d=8 --set chute.width_d=4 --set chute.thickness_d=4"
    " --set chute.settle_max_tau=20 --set output.figures=false";

/// Runs `command` with checkpoints every tau into dir; the older of its two kept checkpoints,
/// continued to the newer one's step, must equal the newer one bit for bit (both in the same
/// phase). Returns the engine on the newest.
app::CheckpointEngine requireContinuesToNewer(const std::string& command, const fs::path& dir) {
  const auto r = runGranflow(command + kChute + " --set chute.checkpoint_interval_tau=1 --set output.dir=" + dir.string());
  INFO(r.output);
  REQUIRE(r.status == 0);
  const auto ckpts = app::checkpointsNewestFirst(dir / "checkpoints");
  REQUIRE(ckpts.size() == 2);
  app::CheckpointEngine older = app::continueCheckpoint(ckpts[1]);
  const app::CheckpointEngine newer = app::continueCheckpoint(ckpts[0]);
  REQUIRE(older.where == newer.where);
  REQUIRE(newer.engine->steps() > older.engine->steps());
  older.engine->run(newer.engine->steps() - older.engine->steps());
  const dem::Particles &a = older.engine->particles(), &b = newer.engine->particles();
  REQUIRE(a.size() == b.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    differ += a.x[i] != b.x[i] || a.z[i] != b.z[i] || a.vx[i] != b.vx[i] || a.wy[i] != b.wy[i] || a.fx[i] != b.fx[i];
  CHECK(differ == 0);
  CHECK(older.engine->time() == newer.engine->time());
  return app::continueCheckpoint(dir / "checkpoints");  // a directory: its newest
}

}  // namespace

TEST_CASE("An engine on a dem or steady checkpoint continues its run bit for bit", "[cli][checkpoint]") {
  TempDir d;
  SECTION("granflow dem, flow phase") {
    const app::CheckpointEngine c =
        requireContinuesToNewer("dem --set chute.accelerate_time_tau=1 --set chute.t_end_tau=6 --set chute.theta_deg=26", d / "dem");
    CHECK(c.where == "dem run: flow at 26 deg");
    CHECK(c.protocol == "dem");
    CHECK(c.settledH > 2.0);
    CHECK(c.settledH < 6.0);
  }
  SECTION("granflow steady, rods") {
    const app::CheckpointEngine c =
        requireContinuesToNewer("steady --set chute.ar=2 --set chute.theta_deg=30 --set steady.max_tau=6", d / "steady");
    CHECK_THAT(c.where, Catch::StartsWith("steady run: ") && Catch::EndsWith(" at 30 deg"));
    CHECK(c.chute.bodies.has_value());
  }
}

TEST_CASE("granflow bench dem --from times a checkpoint's state, and unusable states are refused by name", "[cli][checkpoint][bench]") {
  TempDir d;
  const auto run = runGranflow("dem" + kChute + " --set chute.accelerate_time_tau=1 --set chute.t_end_tau=2 --set chute.theta_deg=26"
                               " --set chute.checkpoint_interval_tau=1 --set output.dir=" + (d / "dem").string());
  REQUIRE(run.status == 0);
  const fs::path newest = app::checkpointsNewestFirst(d / "dem" / "checkpoints").front();
  const auto b = runGranflow("bench dem --threads 2 --from " + newest.string() + " --out " + (d / "bench").string());
  INFO(b.output);
  REQUIRE(b.status == 0);
  CHECK_THAT(b.output, Catch::Contains("dem run: flow at 26 deg"));
  const app::CsvTable t = app::readCsv(d / "bench" / "bench_dem.csv", {"AR", "H", "threads", "atoms", "atom_steps_per_s", "wall_s_per_tau", "u"},
                                       {"bodies", "best_atom_steps_per_s", "steps_per_list_build", "steps_per_near_build", "lammps_atom_steps_per_s", "lammps_best_atom_steps_per_s",
                                        "ratio_to_lammps"});
  REQUIRE(t.rows.size() == 2);
  auto at = [&t](std::size_t row, const char* name) { return t.rows[row][static_cast<std::size_t>(t.column(name))]; };
  for (std::size_t k = 0; k < 2; ++k) {
    CHECK(at(k, "threads") == static_cast<double>(k + 1));
    CHECK(at(k, "atom_steps_per_s") > 1e4);
    CHECK(at(k, "u") > 0.05);  // the layer flows at 26 deg after the 60 deg phase
    CHECK(at(k, "steps_per_list_build") > 10.0);  // the list is kept between builds
    // a near list lives shorter than the list (a skin of 0.01 d against the list's)
    CHECK(at(k, "steps_per_near_build") > 1.0);
    CHECK(at(k, "steps_per_near_build") < at(k, "steps_per_list_build"));
  }
  bool noted = false;
  for (const auto& c : t.comments) noted = noted || c.find("state: " + newest.string()) == 0;
  CHECK(noted);

  const auto both = runGranflow("bench dem --part spheres --from " + newest.string() + " --out " + (d / "x").string());
  CHECK(both.status != 0);
  CHECK_THAT(both.output, Catch::Contains("--from") && Catch::Contains("--part"));
  CHECK(!fs::exists(d / "x"));

  const auto none = runGranflow("bench dem --from " + (d / "nothing.h5").string() + " --out " + (d / "y").string());
  CHECK(none.status == 2);
  CHECK_THAT(none.output, Catch::Contains("nothing.h5: no such checkpoint file"));

  // An h_stop checkpoint after its last trial holds only the bed at rest.
  const auto h = runGranflow("hstop" + kChute + " --set hstop.theta_low_deg=12 --set hstop.theta_high_deg=36 --set hstop.resolution_deg=10"
                             " --set chute.checkpoint_interval_tau=2 --set output.dir=" + (d / "h").string());
  INFO(h.output);
  REQUIRE(h.status == 0);
  const fs::path last = app::checkpointsNewestFirst(d / "h" / "checkpoints").front();
  CHECK_THROWS_WITH(app::continueCheckpoint(last), Catch::Contains("between trials holds only the settled bed"));
  const app::CheckpointEngine within = app::continueCheckpoint(app::checkpointsNewestFirst(d / "h" / "checkpoints").back());
  CHECK_THAT(within.where, Catch::StartsWith("h_stop trial at"));
}
