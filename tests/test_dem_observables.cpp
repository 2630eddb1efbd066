// Estimators and observables of the chute protocols against known answers: block-averaged
// errors on correlated series, the steady-state test, orientation statistics, and the stress
// profile of a bed at rest (momentum balance: sigma_xz / sigma_zz = tan theta, sigma_zz = the
// weight above).
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>

#include "granflow/dem/BlockAverage.hpp"
#include "granflow/dem/ChuteProtocols.hpp"
#include "granflow/dem/LayerProfiles.hpp"
#include "granflow/dem/Orientation.hpp"
#include "granflow/dem/SteadyStateTest.hpp"

using namespace granflow::dem;

namespace {

std::vector<double> ar1(std::mt19937_64& rng, std::size_t n, double phi, double sigma) {
  std::normal_distribution<double> z(0.0, sigma * std::sqrt(1.0 - phi * phi));
  std::vector<double> x(n);
  double v = std::normal_distribution<double>(0.0, sigma)(rng);  // stationary start
  for (auto& s : x) {
    v = phi * v + z(rng);
    s = v;
  }
  return x;
}

}  // namespace

TEST_CASE("Block-averaged errors are honest on a correlated AR(1) series", "[dem][statistics]") {
  std::mt19937_64 rng(7);
  const std::size_t n = 8192;
  for (const double phi : {0.0, 0.9, 0.98}) {
    // Exact standard error of the mean of a stationary AR(1) series (large n).
    const double exact = std::sqrt((1.0 + phi) / (1.0 - phi) / static_cast<double>(n));
    int covered = 0;
    double ratio = 0.0;
    const int trials = 300;
    for (int k = 0; k < trials; ++k) {
      const auto b = blockAverage(ar1(rng, n, phi, 1.0));
      covered += std::fabs(b.mean) < 2.0 * b.stdError ? 1 : 0;
      ratio += b.stdError / exact;
    }
    ratio /= trials;
    INFO("phi = " << phi << ": mean estimate / exact = " << ratio << ", 2-sigma coverage " << covered << "/" << trials);
    CHECK(ratio > 0.85);
    CHECK(ratio < 1.25);
    CHECK(covered >= 0.91 * trials);
    CHECK(covered <= 0.995 * trials);
  }
  // The naive error understates a strongly correlated series' error by sqrt((1+phi)/(1-phi)) ~ 10.
  const auto b = blockAverage(ar1(rng, n, 0.98, 1.0));
  CHECK(b.stdError > 5.0 * b.naiveError);
  CHECK(blockAverage(ar1(rng, 1 << 16, 0.9, 1.0)).converged);
}

TEST_CASE("The steady-state test rejects a slow drift and accepts noise about a constant", "[dem][statistics]") {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::vector<double> t, flat, drift;
  for (int k = 0; k < 400; ++k) {
    t.push_back(0.5 * k);
    flat.push_back(1.0 + noise(rng));
    drift.push_back(1.0 + 0.001 * t.back() + noise(rng));  // +20 % over 200 tau
  }
  const auto f = trailingTrend(t, flat, 100.0), d = trailingTrend(t, drift, 100.0);
  CHECK(f.mean == Approx(1.0).epsilon(0.01));
  CHECK(d.change == Approx(0.1).epsilon(0.15));  // 0.001 per tau over the 100 tau window
  CHECK(isSteady(f, 0.02));
  CHECK_FALSE(isSteady(d, 0.02));
  // A short window on the drifting series looks flat only within its noise: still rejected
  // at a tight tolerance when the change is resolved.
  CHECK_FALSE(isSteady(trailingTrend(t, drift, 200.0), 0.05));
}

TEST_CASE("Orientation statistics: director mean, order parameter, preferred angle", "[dem][orientation]") {
  std::mt19937_64 rng(11);
  std::vector<double> aligned(1000, 12.0);
  CHECK(orderParameter(aligned) == Approx(1.0));
  CHECK(directorMean(aligned) == Approx(12.0));
  std::uniform_real_distribution<double> any(-90.0, 90.0);
  std::vector<double> iso(200000);
  for (auto& a : iso) a = any(rng);
  CHECK(orderParameter(iso) == Approx(0.25).margin(0.01));  // isotropic projected angles: 0.25, not 0
  // Around 80 deg +- 20 deg, folded into (-90, 90]: the arithmetic mean is far off, the director mean is 80.
  std::normal_distribution<double> near80(80.0, 20.0);
  std::vector<double> folded(100000);
  double arithmetic = 0.0;
  for (auto& a : folded) {
    a = foldDirector(near80(rng));
    arithmetic += a;
  }
  arithmetic /= static_cast<double>(folded.size());
  CHECK(directorMean(folded) == Approx(80.0).margin(0.3));
  CHECK(std::fabs(arithmetic - 80.0) > 20.0);
  CHECK(preferredAngle(folded, 36) == Approx(77.5).margin(5.1));
  CHECK(foldDirector(95.0) == Approx(-85.0));
  CHECK(foldDirector(-90.0) == Approx(90.0));
  const auto pdf = directorPdf(iso, 18);
  double integral = 0.0;
  for (double v : pdf) integral += v * 10.0;
  CHECK(integral == Approx(1.0));
}

TEST_CASE("A bed at rest on a slope: sigma_xz / sigma_zz = tan theta and sigma_zz is the weight above", "[dem][observables]") {
  ChuteSpec spec;
  spec.L = 10.0;
  spec.W = 5.0;
  spec.H = 10.0;
  const Chute chute = buildChute(spec);
  DemSettings s;
  s.box = chute.box;
  s.contact.kn = s.contact.kt = 2e5;
  s.dt = 1.2e-4;
  s.lossBelowZ = -1.6;
  const SettledBed bed = pluviate(chute, s, 60.0, 1e-7);
  REQUIRE(bed.atRest);
  const double theta = 12.0;  // well below the stopping angle of a 10 d layer (~20 deg)
  s.gravity = tiltedGravity(theta);
  DemEngine e(bed.particles, s);
  // Tilting a bed settled at 0 deg sets off small rearrangements that die out within ~15 tau
  // (measured); relax until the layer is at rest again, at most 40 tau.
  for (int t = 0; t < 40 && (t < 10 || e.kineticEnergy() / static_cast<double>(chute.flowing()) > 1e-7); ++t)
    e.run(static_cast<long>(1.0 / s.dt));
  e.setRecordContactForces(true);
  e.step();
  LayerProfiles profiles(2.0, 16.0, chute.box.Lx, chute.box.Ly, chute.baseCount);
  for (int k = 0; k < 20; ++k) {
    e.run(200);
    profiles.sample(e);
  }
  REQUIRE(e.kineticEnergy() / static_cast<double>(chute.flowing()) < 1e-5);  // still at rest
  const double h = layerThickness(chute, e.particles());
  const LayerProfile p = profiles.result(h, 2.0);
  const auto& P = e.particles();
  const double area = chute.box.Lx * chute.box.Ly, c = std::cos(theta * std::numbers::pi / 180.0);
  int checked = 0;
  for (std::size_t k = 0; k < p.z.size(); ++k) {
    if (p.szz[k] < 0.5) continue;  // the sparse top of the surface layer
    // Mean over the layer of the weight above each height: the mass above z, at z spread over the layer.
    double weight = 0.0;
    const int sub = 20;
    for (int q = 0; q < sub; ++q) {
      const double z = p.z[k] - 1.0 + (q + 0.5) * 2.0 / sub;
      for (std::size_t i = chute.baseCount; i < P.size(); ++i)
        if (P.z[i] > z) weight += P.mass[i];
    }
    weight *= c / (area * sub);
    INFO("layer at z = " << p.z[k] << ": sigma_zz " << p.szz[k] << " vs weight above " << weight << ", mu " << p.mu[k]);
    // Every layer, base and surface included: the contact virial spread along the branch
    // segments is exact up to sampling (measured 0.1 % and 2 %).
    CHECK(p.szz[k] == Approx(weight).epsilon(0.02));
    CHECK(p.mu[k] == Approx(std::tan(theta * std::numbers::pi / 180.0)).epsilon(0.04));
    if (p.included[k]) {
      CHECK(p.phi[k] > 0.5);
      CHECK(p.phi[k] < 0.66);
      ++checked;
    }
  }
  CHECK(checked >= 2);
  CHECK(std::fabs(p.u[2]) < 1e-3);
  // Error bars: a bed at rest barely changes between snapshots, so its layer means are known
  // far better than the 4 % by which mu may differ from tan theta; u's error is below 1e-3.
  for (std::size_t k = 0; k < p.z.size(); ++k) {
    if (p.szz[k] < 0.5) continue;
    CHECK(p.uErr[k] >= 0.0);
    CHECK(p.uErr[k] < 1e-3);
    CHECK(p.muErr[k] < 0.01 * p.mu[k]);
    CHECK(p.phiErr[k] < 0.01);
  }
  // A checkpoint's sums restore the profiles and their error bars exactly; sums from before the
  // series was kept restore the profiles with the error bars unknown.
  LayerProfiles restored(2.0, 16.0, chute.box.Lx, chute.box.Ly, chute.baseCount);
  restored.restoreSums(profiles.sums());
  const LayerProfile r = restored.result(h, 2.0);
  CHECK(r.u == p.u);
  CHECK(r.muErr == p.muErr);
  CHECK(r.uErr == p.uErr);
  // 20 samples: each layer has 16 sums and 4 series values per sample.
  const std::size_t layers = (profiles.sums().size() - 1) / (16 + 4 * 20);
  std::vector<double> old = profiles.sums();
  old.resize(1 + 16 * layers);
  LayerProfiles legacy(2.0, 16.0, chute.box.Lx, chute.box.Ly, chute.baseCount);
  legacy.restoreSums(old);
  const LayerProfile l = legacy.result(h, 2.0);
  CHECK(l.u == p.u);
  CHECK(l.mu == p.mu);
  for (double err : l.uErr) CHECK(std::isnan(err));
  old.push_back(1.0);  // neither layout
  CHECK_THROWS_AS(legacy.restoreSums(old), DemError);
}
