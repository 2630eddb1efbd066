// granflow hstop and granflow steady end to end at the smoke preset: the rows of the data
// contracts are written and read back by the readers `granflow fit` uses; bad brackets and
// runs that stop are reported, never averaged.
#include <catch2/catch.hpp>
#include <fstream>

#include "LayoutCheck.hpp"
#include "TestSupport.hpp"
#include "granflow/app/ContractTables.hpp"
#include "granflow/app/CsvTable.hpp"
#include "granflow/app/Hdf5File.hpp"

using namespace granflow;
using namespace granflow::test;

namespace {
const std::string kSmokeChute =
    " --set contact.preset=smoke --set chute.length_d=10 --set chute.width_d=4 --set chute.thickness_d=6"
    " --set chute.settle_max_tau=40 --set output.figures=false";
}

TEST_CASE("granflow hstop bisects the stopping angle and writes an h_stop row", "[cli][protocols]") {
  TempDir d;
  const auto r = runGranflow("hstop" + kSmokeChute + " --set hstop.theta_low_deg=12 --set hstop.theta_high_deg=36"
                             " --set hstop.resolution_deg=1.5 --set output.dir=" + (d / "o").string());
  INFO(r.output);
  REQUIRE(r.status == 0);
  checkAgainstLayout(d / "o" / "hstop.h5", app::hstopLayout(), {});
  const auto table = app::readHstopTable(d / "o" / "hstop.csv");
  REQUIRE(table.points.size() == 1);
  const auto& p = table.points[0];
  CHECK(p.AR == 1.0);
  CHECK(p.H == Approx(6.0).epsilon(0.2));  // the measured H, not the target
  CHECK(p.thetaStopErr <= 0.75);
  CHECK(p.thetaStopDeg > 12.0);
  CHECK(p.thetaStopDeg < 36.0);
  // theta_stop is the midpoint of the largest stopping and the smallest flowing trial.
  const auto trials = app::readCsv(d / "o" / "hstop_trials.csv", {"theta_deg", "flowing", "still_decelerating", "creeping", "ke_per_particle", "u_window", "u", "h", "tau"});
  double largestStop = -1.0, smallestFlow = 1e9;
  for (const auto& row : trials.rows) {
    const double th = row[static_cast<std::size_t>(trials.column("theta_deg"))];
    if (row[static_cast<std::size_t>(trials.column("flowing"))] > 0.5) smallestFlow = std::min(smallestFlow, th);
    else largestStop = std::max(largestStop, th);
  }
  CHECK(trials.rows.size() >= 5);  // 2 ends + log2(24 / 1.5) bisections
  CHECK(p.thetaStopDeg == Approx(0.5 * (largestStop + smallestFlow)));
  CHECK(p.thetaStopErr == Approx(0.5 * (smallestFlow - largestStop)));
  const auto h5 = app::readHstopTable(d / "o" / "hstop.h5");
  CHECK(h5.points[0].thetaStopDeg == p.thetaStopDeg);

  // A bracket whose low end flows is an error naming the key; nothing is written.
  const auto bad = runGranflow("hstop" + kSmokeChute + " --set hstop.theta_low_deg=34 --set hstop.theta_high_deg=40"
                               " --set output.dir=" + (d / "p").string());
  CHECK(bad.status == 2);
  CHECK_THAT(bad.output, Catch::Contains("hstop.theta_low_deg") && Catch::Contains("flows at the low end"));
  CHECK(isEmptyDir(d / "p"));
}

TEST_CASE("granflow steady averages a steady flow with error bars and profiles", "[cli][protocols]") {
  TempDir d;
  const auto r = runGranflow("steady" + kSmokeChute + " --set chute.theta_deg=26 --set chute.thickness_d=8 --set steady.max_tau=24"
                             " --set observables.profiles=true --set observables.exclude_d=1 --set output.dir=" + (d / "o").string());
  INFO(r.output);
  REQUIRE(r.status == 0);
  checkAgainstLayout(d / "o" / "steady.h5", app::steadyLayout(), {"when steady", "with profiles"});
  const auto table = app::readSteadyTable(d / "o" / "steady.csv");
  REQUIRE(table.points.size() == 1);
  const auto& p = table.points[0];
  CHECK(p.thetaDeg == 26.0);
  CHECK(p.u > 0.05);
  CHECK(p.h == Approx(p.H).epsilon(0.15));  // dilates a little when flowing
  CHECK(p.uErr > 0.0);
  CHECK(p.hErr > 0.0);
  const auto prof = app::readCsv(d / "o" / "profiles.csv",
                                 {"z", "u", "omega_y", "gamma_dot", "phi", "temperature", "sxx", "syy", "szz", "sxz", "szz_kinetic",
                                  "sxz_kinetic", "mu", "I", "included", "u_err", "phi_err", "omega_y_err", "mu_err"},
                                 {}, {"u_err", "phi_err", "omega_y_err", "mu_err"});
  REQUIRE(prof.rows.size() >= 3);
  auto col = [&](const char* name, std::size_t k) { return prof.rows[k][static_cast<std::size_t>(prof.column(name))]; };
  // u grows from the base to the surface; the shear stress carries the slope's weight: mu
  // within 25 % of tan 26 deg in the included layers even in this smoke run (not yet steady).
  CHECK(col("u", prof.rows.size() - 1) > col("u", 0));
  int included = 0;
  for (std::size_t k = 0; k < prof.rows.size(); ++k)
    if (col("included", k) > 0.5) {
      CHECK(col("mu", k) == Approx(std::tan(26.0 * 3.14159265358979 / 180.0)).epsilon(0.25));
      // A flowing layer has error bars, smaller than the layer's own value.
      CHECK(col("u_err", k) > 0.0);
      CHECK(col("u_err", k) < col("u", k));
      CHECK(col("mu_err", k) > 0.0);
      CHECK(col("mu_err", k) < 0.25 * col("mu", k));
      ++included;
    }
  CHECK(included >= 1);
  // A summary that is nan says why (too few layers outside the excluded zones), and only then.
  if (included < 2) CHECK_THAT(r.output, Catch::Contains("only one layer") && Catch::Contains("lower [observables] exclude_d"));
  else CHECK_THAT(r.output, !Catch::Contains("lower [observables] exclude_d"));
  const auto thin = runGranflow("steady" + kSmokeChute + " --set chute.theta_deg=26 --set chute.thickness_d=8 --set steady.max_tau=24"
                                " --set observables.profiles=true --set observables.exclude_d=4 --set output.dir=" + (d / "x").string());
  INFO(thin.output);
  CHECK(thin.status == 0);
  CHECK_THAT(thin.output, Catch::Contains("k_omega = nan") &&
                              Catch::Contains("k_omega and bulk mu are nan: no layer of layer_d = 2 d lies outside the excluded zones (exclude_d = 4 d"));
  const app::Hdf5Reader h5(d / "o" / "steady.h5");
  CHECK(h5.exists("/profiles/mu"));
  CHECK(h5.exists("/steady/u"));
  CHECK(h5.stringAttribute("/", "status") == "steady");
  const auto err = app::readCsv(d / "o" / "error_vs_time.csv", {"averaged_tau", "wall_s", "u", "u_err", "h", "h_err"});
  CHECK(err.rows.size() >= 4);

  // Below its stopping angle the layer stops: reported, nothing averaged, no contract row.
  const auto stop = runGranflow("steady" + kSmokeChute + " --set chute.theta_deg=8 --set output.dir=" + (d / "s").string());
  INFO(stop.output);
  CHECK(stop.status == 0);
  CHECK_THAT(stop.output, Catch::Contains("the flow stopped"));
  CHECK_FALSE(std::filesystem::exists(d / "s" / "steady.csv"));
  CHECK(std::filesystem::exists(d / "s" / "steady_timeseries.csv"));
}

TEST_CASE("granflow steady with rods writes a contract row with their AR and orientation statistics", "[cli][protocols][clump]") {
  TempDir d;
  const auto r = runGranflow("steady --set chute.ar=1.5 --set chute.length_d=6 --set chute.width_d=3 --set chute.thickness_d=8"
                             " --set contact.preset=smoke --set chute.settle_max_tau=20 --set chute.theta_deg=33 --set steady.tolerance=0.5 --set steady.max_tau=30"
                             " --set observables.orientation=true --set observables.exclude_d=1 --set output.figures=false --set output.dir=" +
                             (d / "o").string());
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.output, Catch::Contains("rods (AR 1.5, 2 spheres each"));
  checkAgainstLayout(d / "o" / "steady.h5", app::steadyLayout(), {"when steady", "with orientation"});
  const auto table = app::readSteadyTable(d / "o" / "steady.csv");
  REQUIRE(table.points.size() == 1);
  CHECK(table.points[0].AR == 1.5);
  const app::Hdf5Reader h5(d / "o" / "steady.h5");
  const double S = h5.realAttribute("/orientation", "S_xz");
  CHECK(S > -0.5);
  CHECK(S <= 1.0);
  CHECK(h5.realAttribute("/orientation", "samples") > 100.0);
  const auto pdf = h5.dataset("/orientation/pdf_alpha_xz");
  double integral = 0.0;
  for (double v : pdf) integral += v * 180.0 / static_cast<double>(pdf.size());
  CHECK(integral == Approx(1.0));
  // The spheres-only options are refused for rods' P where they make no sense.
  const auto bad = runGranflow("steady --set chute.spheres_per_rod=3 --set output.dir=" + (d / "p").string());
  CHECK(bad.status == 2);
  CHECK_THAT(bad.output, Catch::Contains("chute.spheres_per_rod") && Catch::Contains("rods only"));
  const auto sph = runGranflow("steady --set observables.orientation=true --set output.dir=" + (d / "q").string());
  CHECK(sph.status == 2);
  CHECK_THAT(sph.output, Catch::Contains("observables.orientation") && Catch::Contains("needs rods"));
  CHECK_FALSE(std::filesystem::exists(d / "q"));
}

TEST_CASE("granflow bench dem and bench steady --quick write their tables", "[cli][bench]") {
  TempDir d;
  const auto dem = runGranflow("bench dem --quick --out " + (d / "d").string());
  INFO(dem.output);
  CHECK(dem.status == 0);
  CHECK(std::filesystem::exists(d / "d" / "bench_dem.csv"));
  CHECK(std::filesystem::exists(d / "d" / "bench_dem_extremes.csv"));
  // --lammps without LAMMPS: a clear message, exit 2, nothing written.
  const auto noLammps = runGranflow("bench dem --quick --lammps --out " + (d / "l").string(), "env PATH=/nonexistent ");
  CHECK(noLammps.status == 2);
  CHECK_THAT(noLammps.output, Catch::Contains("`lmp` is not on PATH"));
  CHECK(isEmptyDir(d / "l"));
  const auto st = runGranflow("bench steady --quick --out " + (d / "s").string());
  INFO(st.output);
  CHECK(st.status == 0);
  CHECK_THAT(st.output, Catch::Contains("bias of smoke against fast"));
  const auto t = app::readCsv(d / "s" / "bench_steady.csv", {"preset", "averaged_tau", "wall_s", "u", "u_err", "h", "h_err"});
  // Eight checkpoints per preset, each with a real (non-zero) error bar.
  REQUIRE(t.rows.size() == 16);
  for (const auto& row : t.rows) CHECK(row[4] > 0.0);
  CHECK(t.rows.back()[4] > 0.0);
}
