// The h_stop trial rule (dem::classifyTrial) on three trials measured with granflow's DEM and
// kept in the repository (docs/validation/hstop_protocol: AR 1, H = 10 d settled to 9.25 d,
// paper preset, each trial watched for 1000 tau and more). Replayed sample by sample as the
// protocol sees them, the rule must give the verdicts the long records show: 21 deg at rest,
// 22 deg creeping (it creeps at Fr 0.03-0.13 and stops at 1256 tau), 23 deg flowing.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "granflow/app/CsvTable.hpp"
#include "granflow/dem/ChuteProtocols.hpp"

using namespace granflow;

namespace {

struct Decision {
  dem::TrialVerdict verdict = dem::TrialVerdict::Undecided;
  double tau = 0.0;
};

/// The first verdict of the rule on the trial at `theta` ("22.0"), replayed up to observe_tau.
Decision replay(const std::string& theta, const dem::HstopSpec& spec, double h, const std::string& study = "") {
  const auto file = std::filesystem::path(GRANFLOW_SOURCE_DIR) / "docs/validation/hstop_protocol" / study / ("trial_theta" + theta + ".csv");
  const app::CsvTable table = app::readCsv(file, {"t_tau", "u"});
  const auto it = static_cast<std::size_t>(table.column("t_tau")), iu = static_cast<std::size_t>(table.column("u"));
  std::vector<double> ts, us;
  for (const auto& row : table.rows) {
    if (row[it] > spec.observeTau) break;
    ts.push_back(row[it]);
    us.push_back(row[iu]);
    if (const auto v = dem::classifyTrial(ts, us, h, spec); v != dem::TrialVerdict::Undecided) return {v, row[it]};
  }
  return {};
}

/// The paper preset's h_stop rule (apps/lib/src/DemScene.cpp).
dem::HstopSpec paperRule() {
  dem::HstopSpec s;
  s.observeTau = 1000.0;
  s.windowTau = 50.0;
  s.creepFroude = 0.1;
  return s;
}

}  // namespace

TEST_CASE("h_stop rule on measured trials: stopped at 21 deg, creeping at 22, flowing at 23", "[dem][hstop]") {
  const dem::HstopSpec spec = paperRule();
  // The verdicts hold for any h the creeping layer can have (settled 9.25 d, a little dilated).
  for (const double h : {9.25, 9.4, 9.6}) {
    INFO("h = " << h);
    const Decision d21 = replay("21.0", spec, h), d22 = replay("22.0", spec, h), d23 = replay("23.0", spec, h);
    // Decaying to rest, it falls below the creep Froude number at 116 tau, before its window
    // mean u falls below stopped_u (185 tau): not flowing either way, decided sooner.
    CHECK(d21.verdict == dem::TrialVerdict::Creeping);
    CHECK(d21.tau == Approx(116.0).margin(3.0));
    CHECK(d22.verdict == dem::TrialVerdict::Creeping);
    CHECK(d22.tau == Approx(175.0).margin(10.0));
    CHECK(d23.verdict == dem::TrialVerdict::Flowing);
    CHECK(d23.tau == Approx(173.0).margin(5.0));
  }
}

TEST_CASE("h_stop rule on a thin layer's slow flow: flowing, as its 1000 tau record shows", "[dem][hstop]") {
  // H = 4 d (settled 3.38 d) at 25.25 deg flows on for 1000 tau at window Fr 0.08-0.20.
  const Decision d = replay("25.25", paperRule(), 3.3, "H4");
  CHECK(d.verdict == dem::TrialVerdict::Flowing);
  CHECK(d.tau == Approx(110.0).margin(5.0));
}

TEST_CASE("h_stop rule without the creep test calls the 22 deg creeper flowing (the bias it removes)", "[dem][hstop]") {
  dem::HstopSpec spec = paperRule();
  spec.creepFroude = 0.0;
  const Decision d21 = replay("21.0", spec, 9.4);
  CHECK(d21.verdict == dem::TrialVerdict::Stopped);
  CHECK(d21.tau == Approx(185.0).margin(5.0));
  const Decision d22 = replay("22.0", spec, 9.4);
  CHECK(d22.verdict == dem::TrialVerdict::Flowing);
  CHECK(d22.tau == Approx(212.0).margin(5.0));
  // The 10 tau window of the first protocol called even the 21 deg trial flowing (at 121 tau).
  spec.windowTau = 10.0;
  const Decision d21short = replay("21.0", spec, 9.4);
  CHECK(d21short.verdict == dem::TrialVerdict::Flowing);
  CHECK(d21short.tau == Approx(121.0).margin(3.0));
}

TEST_CASE("h_stop rule: undecided before two windows, stopped after one, creeping needs a moving layer", "[dem][hstop]") {
  dem::HstopSpec spec = paperRule();
  std::vector<double> t, u;
  for (int k = 1; k <= 160; ++k) { t.push_back(0.5 * k); u.push_back(0.2); }  // 80 tau at u = 0.2, Fr = 0.066 at h = 9.25
  CHECK(dem::classifyTrial(t, u, 9.25, spec) == dem::TrialVerdict::Undecided);  // one window and a half
  for (int k = 161; k <= 200; ++k) { t.push_back(0.5 * k); u.push_back(0.2); }
  CHECK(dem::classifyTrial(t, u, 9.25, spec) == dem::TrialVerdict::Creeping);
  CHECK(dem::classifyTrial(t, u, 1.0, spec) == dem::TrialVerdict::Flowing);  // Fr = 0.2 on a thin layer, steady
  std::vector<double> rest(u.size(), 1e-4);
  CHECK(dem::classifyTrial(std::vector<double>(t.begin(), t.begin() + 101), std::vector<double>(rest.begin(), rest.begin() + 101), 9.25,
                           spec) == dem::TrialVerdict::Stopped);
}
