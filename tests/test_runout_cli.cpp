// granflow runout end to end: outputs, their consistency, and refused scenes.
#include <catch2/catch.hpp>

#include "TestSupport.hpp"
#include "granflow/app/Hdf5File.hpp"

using namespace granflow::test;

TEST_CASE("granflow runout writes a consistent runout record", "[cli][runout]") {
  TempDir d;
  const auto out = d / "run";
  const auto r = runGranflow("runout --set output.dir=" + out.string() +
                             " --set output.figures=false --set run.stations_m=[0.5,1.0]");
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.output, Catch::Contains("SUNDIALS (ssprk3):") && Catch::Contains("wall time"));
  granflow::app::Hdf5Reader h5(out / "runout.h5");
  std::vector<unsigned long long> dims;
  const auto h = h5.dataset("/snapshots/h", &dims);
  REQUIRE(dims.size() == 2);
  CHECK(dims[1] == 1000);
  const auto deposit = h5.dataset("/deposit/h");
  double v0 = 0.0, v1 = 0.0;
  const auto sMesh = h5.dataset("/mesh/s");
  const double ds = sMesh[1] - sMesh[0];
  for (std::size_t i = 0; i < 1000; ++i) { v0 += h[i] * ds; v1 += deposit[i] * ds; }
  CHECK(v0 == Approx(0.00133).epsilon(1e-3));
  CHECK(v1 == Approx(v0).epsilon(1e-12));  // closed domain: nothing leaves
  for (double x : deposit) CHECK(x >= 0.0);
  std::ifstream summary(out / "summary.csv");
  const std::string text((std::istreambuf_iterator<char>(summary)), std::istreambuf_iterator<char>());
  CHECK_THAT(text, Catch::Contains("runout_distance_m,") && Catch::Contains("angle_of_reach_deg,"));
  CHECK_THAT(h5.stringAttribute("/", "code_version"), Catch::Contains("v0.1.0"));
  CHECK_THAT(h5.stringAttribute("/", "scene"), Catch::Contains("[release]"));
  const auto arrivals = h5.dataset("/stations/arrival_time");
  REQUIRE(arrivals.size() == 2);
  CHECK(arrivals[0] > 0.0);
}

TEST_CASE("A runout that loses mass or ends still moving says so in the text, the CSV and the HDF5 summary", "[cli][runout]") {
  TempDir d;
  const std::string base = "runout " + std::string(GRANFLOW_EXAMPLES_DIR) + "/runout_lab.toml --set output.figures=false "
                           "--set run.stations_m=[0.5] --set material.ar=1.0";
  // 40 deg, 0.6 m of slope and 5 cm of plane: part of the release flows off the downslope end.
  const auto lost = runGranflow(base + " --set topography.slope_angle_deg=40 --set topography.slope_length_m=0.6 "
                                "--set topography.runout_length_m=0.05 --set output.dir=" + (d / "lost").string());
  INFO(lost.output);
  REQUIRE(lost.status == 0);
  CHECK_THAT(lost.output, Catch::Contains("warning:") && Catch::Contains("LEFT THE MESH through the downslope end") &&
                              Catch::Contains("(a lower bound: mass left the mesh)"));
  granflow::app::Hdf5Reader h5(d / "lost" / "runout.h5");
  const double out = h5.realAttribute("/summary", "outflow_fraction");
  CHECK(out > 0.05);
  CHECK(out < 0.95);
  CHECK(h5.realAttribute("/summary", "runout_is_lower_bound") == 1.0);
  CHECK(h5.stringAttribute("/summary", "outflow_through") == "downslope");
  // The mass balance closes with what left: the deposit plus the outflow is the release.
  const auto deposit = h5.dataset("/deposit/h");
  const auto s = h5.dataset("/mesh/s");
  double v1 = 0.0;
  for (double h : deposit) v1 += h * (s[1] - s[0]);
  CHECK(v1 / 0.00133 + out == Approx(1.0).epsilon(2e-3));
  CHECK_THAT(slurp(d / "lost" / "summary.csv"), Catch::Contains("runout_is_lower_bound,1") && Catch::Contains("at_rest,1"));

  // Stopped by t_end_s after 1 s: not at rest, with its speed.
  const auto moving = runGranflow(base + " --set run.t_end_s=1.0 --set output.dir=" + (d / "moving").string());
  REQUIRE(moving.status == 0);
  CHECK_THAT(moving.output, Catch::Contains("NOT AT REST at t_end_s = 1 s: max speed") && Catch::Contains("(still moving)"));
  granflow::app::Hdf5Reader m(d / "moving" / "runout.h5");
  CHECK(m.realAttribute("/summary", "at_rest") == 0.0);
  CHECK(m.realAttribute("/summary", "final_max_speed_m_s") > 0.01);
  CHECK(m.realAttribute("/summary", "runout_is_lower_bound") == 0.0);
}

TEST_CASE("granflow runout refuses inconsistent scenes and writes nothing", "[cli][runout]") {
  TempDir d;
  const auto scene = d.write("bad.toml", "[release]\ncenter_m = 10.0\n");
  const auto out = d / "o";
  auto r = runGranflow("runout " + scene.string() + " --set output.dir=" + out.string());
  CHECK(r.status == 2);
  CHECK_THAT(r.output, Catch::Contains(scene.string() + ":2") && Catch::Contains("must lie on the topography"));
  CHECK(isEmptyDir(out));
  r = runGranflow("runout --set material.ar=4 --set output.dir=" + out.string());
  CHECK(r.status == 2);
  CHECK_THAT(r.output, Catch::Contains("material.ar") && Catch::Contains("outside the calibrated range"));
  r = runGranflow("runout --set topography.kind=profile --set output.dir=" + out.string());
  CHECK(r.status == 2);
  CHECK_THAT(r.output, Catch::Contains("profile_file"));
  r = runGranflow("runout --set numerics.cfl=1.5");
  CHECK(r.status == 2);
  CHECK_THAT(r.output, Catch::Contains("numerics.cfl") && Catch::Contains("(0, 1]"));
  CHECK(isEmptyDir(out));
}

TEST_CASE("A terrain profile from CSV runs", "[cli][runout]") {
  TempDir d;
  const auto prof = d.write("p.csv", "x,z\n0,1.0\n1.0,0.4\n1.5,0.15\n2.0,0.05\n3.5,0.0\n");
  const auto r = runGranflow("runout --set topography.kind=profile --set topography.profile_file=" + prof.string() +
                             " --set output.figures=false --set output.dir=" + (d / "o").string());
  INFO(r.output);
  CHECK(r.status == 0);
  CHECK(std::filesystem::exists(d / "o" / "deposit.csv"));
  // A point that cannot be used is named by its line in the file.
  const auto bad = d.write("q.csv", "x,z\n# a comment\n0,1.0\n1.0,0.4\n0.9,0.15\n2.0,0.05\n");
  const auto e = runGranflow("runout --set topography.kind=profile --set topography.profile_file=" + bad.string() +
                             " --set output.dir=" + (d / "e").string());
  CHECK(e.status == 2);
  CHECK_THAT(e.output, Catch::Contains("topography.profile_file: " + bad.string() + ":5: terrain profile: x must increase strictly"));
  CHECK(isEmptyDir(d / "e"));
}

TEST_CASE("granflow bench shallow --quick writes its work-precision table", "[cli][bench]") {
  TempDir d;
  const auto r = runGranflow("bench shallow --quick --out " + (d / "b").string());
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.output, Catch::Contains("Mangeney dam break") && Catch::Contains("SUNDIALS / bare"));
  CHECK(std::filesystem::exists(d / "b" / "bench_shallow.csv"));
  CHECK(std::filesystem::exists(d / "b" / "bench_shallow_cost.csv"));
}
