// The documented HDF5 layouts (docs/output-layouts.md) against real outputs, both ways: every
// dataset a command writes is documented with its units and description attributes, and every
// dataset documented for that run is there.
#include <catch2/catch.hpp>

#include <set>

#include "LayoutCheck.hpp"
#include "TestSupport.hpp"
#include "granflow/app/Hdf5File.hpp"
#include "granflow/app/OutputLayout.hpp"

using namespace granflow::test;
namespace app = granflow::app;


TEST_CASE("docs/output-layouts.md is the output of `granflow layouts`", "[docs][layouts]") {
  CHECK(slurp(std::filesystem::path(GRANFLOW_SOURCE_DIR) / "docs/output-layouts.md") == app::outputLayoutsMarkdown());
}

TEST_CASE("runout and compare write exactly their documented HDF5 layouts", "[cli][layouts]") {
  TempDir d;
  const std::string src = GRANFLOW_SOURCE_DIR;
  const std::string quiet = " --set output.figures=false";
  struct Case {
    std::string args, file;
    const app::FileLayout* layout;
    std::set<std::string> holds;
  };
  const std::vector<Case> cases{
      {"runout --set numerics.cells=400 --set run.stations_m=[0.5]", "runout.h5", &app::runoutLayout1D(), {}},
      {"compare --set numerics.cells=300 --set compare.samples=2 --set compare.ar_list=[1.0,3.0]", "compare.h5",
       &app::compareLayout1D(), {}},
      {"runout " + src + "/examples/runout_cap_2d.toml --set grid.cell_size_m=0.1 --set run.t_end_s=0.3", "runout.h5",
       &app::runoutLayout2D(), {}},
      {"runout " + src + "/examples/runout_avaAlr.toml --set grid.cell_size_m=40 --set run.t_end_s=20", "runout.h5",
       &app::runoutLayout2D(), {"on a DEM", "on a DEM with a polygon release"}},
      {"compare " + src + "/examples/compare_avaAlr.toml --set grid.cell_size_m=40 --set compare.samples=1 "
       "--set compare.ar_list=[1.0,3.0] --set run.t_end_s=20",
       "compare.h5", &app::compareLayout2D(), {}}};
  int k = 0;
  for (const auto& c : cases) {
    const auto out = d / ("o" + std::to_string(k++));
    const auto r = runGranflow(c.args + quiet + " --set output.dir=" + out.string());
    INFO(c.args << "\n" << r.output);
    REQUIRE(r.status == 0);
    checkAgainstLayout(out / c.file, *c.layout, c.holds);
  }
}
