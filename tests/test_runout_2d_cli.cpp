// granflow runout on a 2-D scene end to end: the example at a coarser grid, its outputs'
// layout (snapshots (time, ny, nx), mesh/x, mesh/y, the XDMF sidecar), the mass balance and
// the refusals of scenes mixing 1-D and 2-D keys.
#include <catch2/catch.hpp>

#include <fstream>
#include <numeric>

#include "TestSupport.hpp"
#include "granflow/app/Hdf5File.hpp"

using namespace granflow::test;

namespace {
const std::string kExample = std::string(GRANFLOW_SOURCE_DIR) + "/examples/runout_cap_2d.toml";
}

TEST_CASE("granflow runout runs the 2-D example and writes a self-consistent record", "[cli][runout][2d]") {
  TempDir d;
  const auto out = d / "run";
  const auto r = runGranflow("runout " + kExample + " --set output.dir=" + out.string() +
                             " --set output.figures=false --set grid.cell_size_m=0.1 --set run.t_end_s=0.4");
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.output, Catch::Contains("runout (2-D)") && Catch::Contains("ERKStep") && Catch::Contains("NOT AT REST"));
  granflow::app::Hdf5Reader h5(out / "runout.h5");
  std::vector<unsigned long long> dims, mdims;
  const auto h = h5.dataset("/snapshots/h", &dims);
  const auto x = h5.dataset("/mesh/x"), y = h5.dataset("/mesh/y");
  REQUIRE(dims.size() == 3);
  CHECK(dims[0] == 5);  // t = 0, 0.1, ..., 0.4
  CHECK(dims[1] == y.size());
  CHECK(dims[2] == x.size());
  CHECK(x.size() == 74);
  // Distinct, increasing snapshot times (ParaView's XDMF reader drops a grid whose time repeats).
  const auto times = h5.dataset("/snapshots/t");
  for (std::size_t k = 1; k < times.size(); ++k) CHECK(times[k] > times[k - 1] + 1e-6);
  CHECK(y.size() == 60);
  const auto peak = h5.dataset("/peak/depth", &mdims);
  CHECK(mdims == std::vector<unsigned long long>{dims[1], dims[2]});
  const auto cosTheta = h5.dataset("/mesh/cos_theta");
  // The released volume: sum h / cos(theta) dA = volume_m3, at every snapshot (nothing leaves).
  const double dA = 0.1 * 0.1;
  const std::size_t cells = x.size() * y.size();
  for (std::size_t k = 0; k < dims[0]; ++k) {
    double v = 0.0;
    for (std::size_t c = 0; c < cells; ++c) v += h[k * cells + c] / cosTheta[c] * dA;
    CHECK(v == Approx(0.5).epsilon(1e-12));
  }
  CHECK(*std::max_element(peak.begin(), peak.end()) == Approx(*std::max_element(h.begin(), h.begin() + static_cast<long>(cells))));
  CHECK_THAT(h5.stringAttribute("/", "surface"), Catch::Contains("inclined plane at 30 deg"));
  CHECK_THAT(h5.stringAttribute("/", "scene"), Catch::Contains("elliptic_cap"));
  std::ifstream x5(out / "runout.xdmf");
  const std::string xdmf((std::istreambuf_iterator<char>(x5)), std::istreambuf_iterator<char>());
  CHECK_THAT(xdmf, Catch::Contains("2DCoRectMesh") && Catch::Contains("runout.h5:/snapshots/h") &&
                       Catch::Contains("CollectionType=\"Temporal\""));
  std::ifstream s(out / "summary.csv");
  const std::string summary((std::istreambuf_iterator<char>(s)), std::istreambuf_iterator<char>());
  CHECK_THAT(summary, Catch::Contains("release_volume_m3,0.5") && Catch::Contains("granflow runout") &&
                          Catch::Contains("outflow_east_m3,"));
}

TEST_CASE("granflow runout refuses scenes that mix 1-D and 2-D keys, naming the key", "[cli][runout][2d]") {
  TempDir d;
  const std::string base = " --set output.dir=" + (d / "run").string() + " --set output.figures=false";
  struct Case {
    std::string set, names;
  };
  for (const Case& c : {Case{"--set numerics.cells=100", "numerics.cells"},
                        Case{"--set release.volume_m2=0.1", "release.volume_m2"},
                        Case{"--set release.shape=\"cap\"", "release.shape"},
                        Case{"--set numerics.method=\"cvode\"", "numerics.method"},
                        Case{"--set grid.x_max_m=-1.5", "grid.x_max_m"},
                        Case{"--set release.center_m=6.0", "release.center_m"}}) {
    const auto r = runGranflow("runout " + kExample + base + " " + c.set);
    INFO(c.set << "\n" << r.output);
    CHECK(r.status == 2);
    CHECK_THAT(r.output, Catch::Contains(c.names));
    CHECK(!std::filesystem::exists(d / "run" / "runout.h5"));
  }
  // And a 1-D scene setting a 2-D key.
  const auto r = runGranflow("runout" + base + " --set grid.cell_size_m=0.1");
  CHECK(r.status == 2);
  CHECK_THAT(r.output, Catch::Contains("grid.cell_size_m") && Catch::Contains("1-D"));
}
