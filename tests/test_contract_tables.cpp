#include <catch2/catch.hpp>
#include <cmath>

#include "TestSupport.hpp"
#include "granflow/app/ContractTables.hpp"
#include "granflow/app/CsvTable.hpp"
#include "granflow/app/Hdf5File.hpp"
#include "granflow/app/InputError.hpp"

using namespace granflow::app;
using granflow::test::TempDir;

TEST_CASE("Steady and h_stop tables round-trip through CSV and HDF5", "[contracts]") {
  TempDir d;
  std::vector<granflow::flowrule::SteadyPoint> s{{1.0, 25.0, 20.0, 21.3, 3.1, 0.05, 0.02},
                                                {1.5, 30.0, 15.0, 16.1, 2.2, 0.04, 0.03}};
  std::vector<granflow::flowrule::HstopPoint> h{{1.0, 10.0, 22.4, 0.25}, {1.5, 8.0, 28.0, 0.25}};
  const auto sc = d.write("s.csv", steadyTableCsv(s, "test"));
  const auto hc = d.write("h.csv", hstopTableCsv(h, "test"));
  {
    Hdf5Writer w(d / "c.h5");
    writeSteadyTable(w, s);
    writeHstopTable(w, h);
  }
  for (const auto& [sf, hf] : {std::pair{sc, hc}, std::pair{d / "c.h5", d / "c.h5"}}) {
    const SteadyTable st = readSteadyTable(sf);
    const HstopTable ht = readHstopTable(hf);
    REQUIRE(st.points.size() == 2);
    CHECK(st.points[1].u == 2.2);
    CHECK(st.points[1].uErr == 0.03);
    REQUIRE(ht.points.size() == 2);
    CHECK(ht.points[0].thetaStopDeg == 22.4);
  }
}

TEST_CASE("Malformed tables are errors naming file, line and reason", "[contracts]") {
  TempDir d;
  const std::string head = "AR,theta_deg,H,h,u\n";
  auto steadyError = [&](const std::string& body) {
    const auto f = d.write("s.csv", body);
    try {
      (void)readSteadyTable(f);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(steadyError("AR,theta_deg,H,h\n1,25,20,21\n"), Catch::Contains("s.csv:1") && Catch::Contains("missing column 'u'"));
  CHECK_THAT(steadyError(head + "1,25,20,21,3\n1,25,20,nan,3\n"), Catch::Contains("s.csv:3") && Catch::Contains("must be finite"));
  CHECK_THAT(steadyError(head + "# c\n1,25,-20,21,3\n"), Catch::Contains("s.csv:3") && Catch::Contains("H = -20 must be in (0, 10000]"));
  // Finite but no flow: a speed of 1e100 sqrt(g d) would dominate the fit (beta ~ 1e97).
  CHECK_THAT(steadyError(head + "1,25,20,21,3\n1,25,20,21,1e100\n"), Catch::Contains("s.csv:3") && Catch::Contains("u = 1e+100 must be in [0, 10000]"));
  CHECK_THAT(steadyError("AR,theta_deg,H,h,u,h_err,u_err\n1,25,20,21,3,30,0.1\n"), Catch::Contains("h_err at most h"));
  CHECK_THAT(steadyError(head + "1,95,20,21,3\n"), Catch::Contains("s.csv:2") && Catch::Contains("theta_deg = 95 is out of range"));
  CHECK_THAT(steadyError(head + "1,90,20,21,3\n"), Catch::Contains("out of range"));
  CHECK_THAT(steadyError(head + "0.5,25,20,21,3\n"), Catch::Contains("AR = 0.5"));
  CHECK_THAT(steadyError(head + "1,25,20,21\n"), Catch::Contains("s.csv:2") && Catch::Contains("4 fields"));
  CHECK_THAT(steadyError(head + "1,25,20,abc,3\n"), Catch::Contains("'abc' is not a number"));
  CHECK_THAT(steadyError("AR,theta_deg,H,h,u,w\n"), Catch::Contains("unknown column 'w'"));
  CHECK_THAT(steadyError(head), Catch::Contains("no data rows"));
  CHECK_THAT(steadyError(""), Catch::Contains("empty file"));

  // A NUL byte in a field is refused, and quoted so that it does not cut the message short.
  CHECK_THAT(steadyError(head + std::string("1,25,20,21\0,3\n", 14)), Catch::Contains("s.csv:2") && Catch::Contains("'21\\x00' is not a number"));

  const auto hf = d.write("h.csv", "AR,H,theta_stop_deg\n1,10,91\n");
  CHECK_THROWS_WITH(readHstopTable(hf), Catch::Contains("h.csv:2") && Catch::Contains("theta_stop_deg = 91"));
  {
    // An extra dataset in an HDF5 table is refused as an extra CSV column is.
    Hdf5Writer w(d / "extra.h5");
    writeHstopTable(w, {{1.0, 10.0, 22.4, 0.25}});
    w.dataset("/hstop/theta_stop_errr", std::vector<double>{0.1});
  }
  CHECK_THROWS_WITH(readHstopTable(d / "extra.h5"), Catch::Contains("unknown dataset /hstop/theta_stop_errr") &&
                                                       Catch::Contains("AR,H,theta_stop_deg,theta_stop_err"));
  const auto bad = d.write("x.h5", "not hdf5");
  CHECK_THROWS_WITH(readHstopTable(bad), Catch::Contains("not an HDF5 file"));
}

TEST_CASE("A column may hold NaN (unknown) or inf (unbounded) only where the reader allows it", "[contracts]") {
  TempDir d;
  const auto f = d.write("p.csv", "z,mu,mu_err\n1,0.45,0.03\n9,96,nan\n");
  const CsvTable t = readCsv(f, {"z", "mu", "mu_err"}, {}, {"mu_err"});
  REQUIRE(t.rows.size() == 2);
  CHECK(std::isnan(t.rows[1][2]));
  CHECK(t.rows[1][1] == 96.0);
  CHECK_THROWS_WITH(readCsv(f, {"z", "mu", "mu_err"}), Catch::Contains("p.csv:3") && Catch::Contains("'mu_err' is nan (must be finite)"));
  // inf (a parameter a fit could not bound) likewise, and only there.
  const auto g = d.write("q.csv", "z,mu,mu_err\n1,0.45,inf\n");
  CHECK(std::isinf(readCsv(g, {"z", "mu", "mu_err"}, {}, {"mu_err"}).rows[0][2]));
  const auto h = d.write("r.csv", "z,mu,mu_err\n1,inf,0.1\n");
  CHECK_THROWS_WITH(readCsv(h, {"z", "mu", "mu_err"}, {}, {"mu_err"}), Catch::Contains("'mu' is inf (must be finite)"));
}
