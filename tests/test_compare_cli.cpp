// granflow compare end to end, and every scene in examples/ as a smoke run.
#include <catch2/catch.hpp>

#include "TestSupport.hpp"
#include "granflow/app/Hdf5File.hpp"

using namespace granflow::test;

TEST_CASE("granflow compare: elongated particles run out less, with error bars", "[cli][compare]") {
  TempDir d;
  const auto out = d / "cmp";
  const auto r = runGranflow("compare --set output.dir=" + out.string() +
                             " --set output.figures=false --set compare.samples=3 --set numerics.cells=400"
                             " --set compare.ar_list=[1.0,1.5,3.0]");
  INFO(r.output);
  REQUIRE(r.status == 0);
  granflow::app::Hdf5Reader h5(out / "compare.h5");
  const auto runout = h5.dataset("/nominal/runout_m");
  REQUIRE(runout.size() == 3);
  // tan(theta1) rises from 0.352 (AR 1) to 0.551 (AR 3): the front travels much less.
  CHECK(runout[0] > 1.5 * runout[2]);
  CHECK(runout[1] < runout[0]);
  std::vector<unsigned long long> dims;
  const auto samples = h5.dataset("/samples/runout_m", &dims);
  REQUIRE(dims == std::vector<unsigned long long>{3, 3});
  double spread = 0.0;
  for (int k = 0; k < 3; ++k) spread += std::fabs(samples[static_cast<std::size_t>(3 + k)] - runout[1]);
  CHECK(spread > 0.0);  // the Monte Carlo draws differ from the nominal run
  for (const char* f : {"compare.csv", "compare_deposits.csv", "compare_fronts.csv"})
    CHECK(std::filesystem::exists(out / f));
}

TEST_CASE("granflow compare refuses an AR outside the calibration", "[cli][compare]") {
  TempDir d;
  const auto r = runGranflow("compare --set compare.ar_list=[1.0,3.5] --set output.dir=" + (d / "o").string());
  CHECK(r.status == 2);
  CHECK_THAT(r.output, Catch::Contains("compare.ar_list") && Catch::Contains("outside the calibrated range"));
  CHECK(isEmptyDir(d / "o"));
}

TEST_CASE("Every example scene runs (shortened)", "[cli][examples]") {
  TempDir d;
  const std::string ex = GRANFLOW_EXAMPLES_DIR;
  const std::string common = " --set output.figures=false --set output.dir=";
  struct Case { const char* command; const char* scene; const char* shorten; };
  const Case cases[] = {
      {"calibration", "calibration.toml", ""},
      {"runout", "runout_lab.toml", " --set numerics.cells=300"},
      {"runout", "runout_cap_2d.toml", " --set grid.cell_size_m=0.1 --set run.t_end_s=0.2"},
      {"runout", "runout_avaAlr.toml", " --set grid.cell_size_m=40 --set run.t_end_s=5"},
      {"compare", "compare_ar.toml", " --set numerics.cells=300 --set compare.samples=1 --set compare.ar_list=[1.0,3.0]"},
      {"compare", "compare_avaAlr.toml", " --set grid.cell_size_m=40 --set compare.samples=1 --set compare.ar_list=[1.0] --set run.t_end_s=5"},
      {"compare", "compare_field.toml", " --set numerics.cells=200 --set compare.samples=1 --set compare.ar_list=[1.0,3.0]"},
      {"steady", "chute_steady.toml", " --set contact.preset=smoke --set chute.length_d=8 --set chute.width_d=4 --set chute.thickness_d=4"
                                      " --set chute.settle_max_tau=20 --set steady.max_tau=5"},
      {"hstop", "chute_hstop.toml", " --set contact.preset=smoke --set chute.length_d=8 --set chute.width_d=4 --set chute.thickness_d=4"
                                    " --set chute.settle_max_tau=20 --set hstop.theta_low_deg=10 --set hstop.theta_high_deg=40"
                                    " --set hstop.resolution_deg=10"},
      // Run end to end by its own test (test_campaign.cpp); here its plan.
      {"campaign plan", "campaign_smoke.toml", ""},
      {"campaign plan", "campaign_ar1.toml", ""},
      {"campaign plan", "campaign_ar15.toml", ""},
      {"campaign plan", "campaign_paper.toml", ""},
  };
  int scenes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(ex))
    if (entry.path().extension() == ".toml") ++scenes;
  CHECK(scenes == static_cast<int>(std::size(cases)));  // a new example needs a case here
  int k = 0;
  for (const auto& c : cases) {
    // Each its own directory: a fresh run refuses another run's checkpoints.
    const auto r = runGranflow(std::string(c.command) + " " + ex + "/" + c.scene + c.shorten + common + (d / std::to_string(k++)).string());
    INFO(c.scene << ":\n" << r.output);
    CHECK(r.status == 0);
  }
}
