// The sphere DEM engine: contact law, integrator and neighbour search against analytic results.
#include <catch2/catch.hpp>
#include <random>
#include <set>

#include "granflow/dem/DemEngine.hpp"

using namespace granflow::dem;

namespace {

// Head-on impact of two unit spheres at relative speed 1; returns the restitution coefficient.
double binaryRestitution(double dt) {
  Particles p;
  p.add(0.0, 0.0, 0.0, 1.0, false);
  p.add(1.001, 0.0, 0.0, 1.0, false);
  p.vx = {0.5, -0.5};
  DemSettings s;
  s.gravity = {0.0, 0.0, 0.0};
  s.dt = dt;
  DemEngine e(p, s);
  while (e.particles().x[1] - e.particles().x[0] > 1.0 || e.time() < 1e-3) e.step();  // contact
  while (e.particles().x[1] - e.particles().x[0] < 1.0) e.step();                     // rebound
  return (e.particles().vx[1] - e.particles().vx[0]) / 1.0;
}

// A unit sphere resting on the flat wall, launched along x at speed v0.
DemEngine slider(double v0, bool lockRotation, double dt = 6.26e-5) {
  Particles p;
  const double kn = 7.5e5;
  p.add(0.0, 0.0, 0.5 - 1.0 / kn, 1.0, false);  // at its static overlap m g / k_n
  p.vx = {v0};
  DemSettings s;
  s.dt = dt;
  s.wall = FlatWall{0.0};
  DemEngine e(p, s);
  if (lockRotation) e.lockRotation(0);
  return e;
}

}  // namespace

TEST_CASE("Normal binary impact has e = 0.56", "[dem][contact]") {
  const double paper = binaryRestitution(6.26e-5), fine = binaryRestitution(6.26e-6);
  INFO("e at the paper's dt: " << paper << ", at dt/10: " << fine);
  CHECK(fine == Approx(0.56).epsilon(0.01));
  CHECK(paper == Approx(0.56).epsilon(0.03));
}

TEST_CASE("A sphere sliding with rotation locked decelerates at mu g", "[dem][contact]") {
  DemEngine e = slider(1.0, true);
  e.run(static_cast<long>(1.0 / 6.26e-5));
  const double decel = (1.0 - e.particles().vx[0]) / e.time();
  CHECK(decel == Approx(0.5).epsilon(0.01));
}

TEST_CASE("A sphere launched without spin ends up rolling at 5/7 of its speed", "[dem][contact]") {
  DemEngine e = slider(1.0, false);
  e.run(static_cast<long>(2.0 / 6.26e-5));  // sliding stops after 2 v0 / (7 mu g) = 0.57 tau
  const auto& p = e.particles();
  CHECK(p.vx[0] == Approx(5.0 / 7.0).epsilon(0.01));
  CHECK(p.wy[0] * 0.5 == Approx(p.vx[0]).epsilon(0.01));  // rolling without slip
}

TEST_CASE("An elastic frictionless gas conserves energy and momentum", "[dem][conservation]") {
  const double L = 10.94;  // 500 unit spheres at volume fraction 0.2
  Particles p;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> pos(0.0, L);
  std::normal_distribution<double> vel(0.0, 0.5);
  while (p.size() < 500) {
    const double x = pos(rng), y = pos(rng), z = pos(rng);
    bool ok = true;
    for (std::size_t k = 0; k < p.size() && ok; ++k) {
      const double dx = Box::wrap(x - p.x[k], L), dy = Box::wrap(y - p.y[k], L), dz = Box::wrap(z - p.z[k], L);
      ok = dx * dx + dy * dy + dz * dz > 1.05 * 1.05;
    }
    if (!ok) continue;
    p.add(x, y, z, 1.0, false);
    p.vx.back() = vel(rng);
    p.vy.back() = vel(rng);
    p.vz.back() = vel(rng);
  }
  DemSettings s;
  s.gravity = {0.0, 0.0, 0.0};
  s.box = {L, L, L};
  s.contact.restitution = 1.0;
  s.contact.mu = 0.0;
  DemEngine e(p, s);
  auto total = [&] { return e.kineticEnergy() + e.elasticEnergy(); };
  auto momentum = [&] {
    double m = 0.0;
    for (double v : e.particles().vx) m += v;
    return m;
  };
  const double e0 = total(), p0 = momentum();
  double maxErr = 0.0, firstHalf = 0.0, secondHalf = 0.0;
  const long steps = 100000;
  for (long k = 0; k < steps; ++k) {
    e.step();
    const double err = (total() - e0) / e0;
    maxErr = std::max(maxErr, std::fabs(err));
    (k < steps / 2 ? firstHalf : secondHalf) += err / (steps / 2);
  }
  INFO(e.collisions() << " collisions; max relative energy error " << maxErr << "; mean error first half "
                      << firstHalf << ", second half " << secondHalf);
  CHECK(e.collisions() > 1000);
  CHECK(maxErr < 1e-3);
  CHECK(std::fabs(secondHalf - firstHalf) < 2e-4);  // no trend
  CHECK(std::fabs(momentum() - p0) < 1e-10);
}

TEST_CASE("The Verlet list equals a brute-force search on periodic configurations", "[dem][neighbors]") {
  std::mt19937_64 rng(9);
  const Box box{8.0, 5.0, 0.0};
  for (int trial = 0; trial < 5; ++trial) {
    Particles p;
    std::uniform_real_distribution<double> ux(0.0, box.Lx), uy(0.0, box.Ly), uz(0.0, 6.0), ud(0.9, 1.1);
    for (int k = 0; k < 300; ++k) p.add(ux(rng), uy(rng), uz(rng), ud(rng), k < 10);
    NeighborList list(box, 0.2);
    list.build(p);
    std::set<std::pair<std::uint32_t, std::uint32_t>> a, b;
    for (const auto& pr : list.pairs()) a.insert({pr.i, pr.j});
    for (const auto& pr : bruteForcePairs(p, box, 0.2)) b.insert(pr);
    CHECK(a == b);
  }
}

TEST_CASE("A time step above t_c/20 is refused with the largest safe one", "[dem][contact]") {
  Particles p;
  p.add(0.0, 0.0, 0.0, 1.0, false);
  DemSettings s;
  s.dt = 2e-3;
  CHECK_THROWS_WITH(DemEngine(p, s), Catch::Contains("exceeds t_c/20") && Catch::Contains("use dt <="));
  s.dt = 6.26e-5;
  const DemEngine ok(p, s);
  CHECK_FALSE(ok.coarseStep());  // the paper's dt is t_c/41.7 for unit spheres
  CHECK(ok.lightestContactTime() / 6.26e-5 == Approx(41.7).margin(0.1));
}

TEST_CASE("An overlap beyond the limit stops the run with the step and time", "[dem][contact]") {
  Particles p;
  p.add(0.0, 0.0, 0.0, 1.0, false);
  p.add(1.01, 0.0, 0.0, 1.0, false);
  p.vx = {200.0, -200.0};
  DemSettings s;
  s.gravity = {0.0, 0.0, 0.0};
  DemEngine e(p, s);
  CHECK_THROWS_WITH(e.run(1000), Catch::Contains("overlap of") && Catch::Contains("at step"));
}
