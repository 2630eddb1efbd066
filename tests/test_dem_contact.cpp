// The sphere DEM engine: contact law, integrator and neighbour search against analytic results.
#include <catch2/catch.hpp>
#include <random>
#include <cmath>
#include <omp.h>
#include <map>
#include <set>

#include "granflow/dem/DemEngine.hpp"
#include "granflow/dem/Chute.hpp"
#include "granflow/dem/SpatialOrder.hpp"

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

// A chute's box with the common soft contact (k_n = k_t = 2e5, Silbert et al. 2001) at its dt,
// for tests that need a flowing pile quickly.
DemSettings softChuteSettings(const Chute& c) {
  DemSettings ds;
  ds.box = c.box;
  ds.contact.kn = ds.contact.kt = 2e5;
  ds.dt = 1.2e-4;
  ds.lossBelowZ = -1.6;
  return ds;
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

TEST_CASE("An elastic sticking impact on the wall keeps its energy, the tangential spring's included", "[dem][conservation]") {
  // No damping, friction too large to slide: over the contact, kinetic (with rotation) plus
  // elastic energy is conserved only if the wall's tangential spring 1/2 k_t |xi|^2 is counted.
  Particles p;
  p.add(0.0, 0.0, 0.5005, 1.0, false);
  p.vx = {0.5};
  p.vz = {-0.5};
  DemSettings s;
  s.gravity = {0.0, 0.0, 0.0};
  s.wall = FlatWall{0.0};
  s.contact.restitution = 1.0;
  s.contact.mu = 100.0;
  DemEngine e(p, s);
  const double e0 = e.kineticEnergy() + e.elasticEnergy();
  double maxErr = 0.0, maxSpring = 0.0;
  long inContact = 0;
  for (long k = 0; k < 200000 && !(inContact > 0 && e.particles().z[0] > 0.5); ++k) {
    e.step();
    if (e.particles().z[0] >= 0.5) continue;
    ++inContact;
    const double delta = 0.5 - e.particles().z[0];
    maxSpring = std::max(maxSpring, (e.elasticEnergy() - 0.5 * s.contact.kn * delta * delta) / e0);
    maxErr = std::max(maxErr, std::fabs(e.kineticEnergy() + e.elasticEnergy() - e0) / e0);
  }
  INFO(inContact << " steps in contact; tangential spring energy up to " << maxSpring << " of the total; max relative error " << maxErr);
  CHECK(inContact > 20);
  CHECK(maxSpring > 0.05);  // the spring does store a sizeable share
  CHECK(maxErr < 2e-3);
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

TEST_CASE("In the build's own cell order the list searches half the cells and still equals brute force", "[dem][neighbors]") {
  std::mt19937_64 rng(10);
  // The second box is narrower than three cells in x: a neighbour cell is reached through both
  // images, and the skipped cells must be told by the wrapped ids.
  for (const Box box : {Box{8.0, 5.0, 0.0}, Box{2.5, 5.0, 0.0}}) {
    for (int trial = 0; trial < 4; ++trial) {
      Particles p;
      std::uniform_real_distribution<double> ux(0.0, box.Lx), uy(0.0, box.Ly), uz(0.0, 6.0), ud(0.9, 1.1);
      for (int k = 0; k < 300; ++k) p.add(ux(rng), uy(rng), uz(rng), ud(rng), k < 10);
      NeighborList list(box, 0.2);
      const std::vector<std::uint32_t> order = list.buildCellOrder(p, 10);
      std::size_t moved = 0;
      for (std::size_t k = 0; k < order.size(); ++k) moved += order[k] != k;
      CHECK(moved > 200);
      reorder(p, order);
      CHECK(list.buildCellOrder(p, 10) == identityPermutation(p.size()));  // now in that order
      list.build(p);
      std::set<std::pair<std::uint32_t, std::uint32_t>> a, b;
      for (const auto& pr : list.pairs()) a.insert({pr.i, pr.j});
      for (const auto& pr : bruteForcePairs(p, box, 0.2)) b.insert(pr);
      CHECK(a.size() == list.pairs().size());
      CHECK(a == b);
    }
  }
}

TEST_CASE("The list built by a team of threads is the one-thread list, histories carried over included", "[dem][neighbors][threads]") {
  std::mt19937_64 rng(11);
  const Box box{8.0, 5.0, 0.0};
  Particles p;
  std::uniform_real_distribution<double> ux(0.0, box.Lx), uy(0.0, box.Ly), uz(0.0, 6.0), ud(0.9, 1.1), nudge(-0.15, 0.15);
  for (int k = 0; k < 400; ++k) p.add(ux(rng), uy(rng), uz(rng), ud(rng), k < 30);
  for (const int team : {1, 2, 3, 5}) {
    NeighborList serial(box, 0.2), shared(box, 0.2);
    serial.build(p);
    shared.build(p);
    // Histories to carry: a spring and a contact flag on every third pair.
    for (NeighborList* l : {&serial, &shared})
      for (std::size_t k = 0; k < l->pairs().size(); k += 3) {
        l->pairs()[k].xi = {1e-3 * static_cast<double>(k), -2e-3, 0.5e-3};
        l->pairs()[k].touching = true;
      }
    Particles moved = p;
    for (std::size_t i = 30; i < moved.size(); ++i) {
      moved.x[i] = std::fmod(moved.x[i] + nudge(rng) + box.Lx, box.Lx);
      moved.z[i] += nudge(rng);
    }
    serial.build(moved);
    int ran = 0;
#pragma omp parallel num_threads(team)
    {
      shared.buildInTeam(moved, omp_get_thread_num(), omp_get_num_threads());
#pragma omp atomic
      ++ran;
    }
    INFO("team " << team << " (" << ran << " threads ran)");
    const auto &a = serial.pairs(), &b = shared.pairs();
    REQUIRE(a.size() == b.size());
    std::size_t differ = 0, carried = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
      differ += a[k].i != b[k].i || a[k].j != b[k].j || a[k].mEff != b[k].mEff || a[k].xi != b[k].xi || a[k].touching != b[k].touching;
      carried += a[k].touching;
    }
    CHECK(differ == 0);
    CHECK(carried > 100);  // histories did survive the rebuild
    CHECK(serial.firstAsJ() == shared.firstAsJ());
    CHECK(serial.asJ() == shared.asJ());
    CHECK(shared.rebuilds() == 2);
  }
}

TEST_CASE("Renumbering the spheres in cell order carries each pair's spring with it", "[dem][neighbors]") {
  std::mt19937_64 rng(13);
  const Box box{8.0, 5.0, 0.0};
  Particles p;
  std::uniform_real_distribution<double> ux(0.0, box.Lx), uy(0.0, box.Ly), uz(0.0, 6.0), ud(0.9, 1.1), s(-1e-3, 1e-3);
  for (int k = 0; k < 400; ++k) p.add(ux(rng), uy(rng), uz(rng), ud(rng), k < 30);
  NeighborList list(box, 0.2);
  list.build(p);
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::array<double, 3>> spring;
  for (auto& pr : list.pairs()) {
    pr.xi = {s(rng), s(rng), s(rng)};
    spring[{pr.i, pr.j}] = pr.xi;
  }
  const std::vector<std::uint32_t> order = cellOrder(p.x, p.y, p.z, box, 1.3, 30);
  const std::vector<std::uint32_t> to = inversePermutation(order);
  Particles q = p;
  reorder(q, order);
  // The base keeps its places, the rest is in cell order (z slowest), and it did move spheres.
  std::size_t moved = 0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (k < 30) CHECK(order[k] == k);
    moved += order[k] != k;
    CHECK(q.x[k] == p.x[order[k]]);
    CHECK(q.radius[k] == p.radius[order[k]]);
  }
  CHECK(moved > 300);
  const double zmin = *std::min_element(p.z.begin() + 30, p.z.end());
  for (std::size_t k = 31; k < q.size(); ++k) CHECK(std::floor((q.z[k] - zmin) / 1.3) >= std::floor((q.z[k - 1] - zmin) / 1.3));
  list.renumber(order);
  NeighborList fresh(box, 0.2);
  fresh.build(q);
  REQUIRE(list.pairs().size() == fresh.pairs().size());
  std::size_t same = 0, negated = 0, wrong = 0;
  for (std::size_t k = 0; k < list.pairs().size(); ++k) {
    const Pair& a = list.pairs()[k];
    wrong += a.i != fresh.pairs()[k].i || a.j != fresh.pairs()[k].j;
    const std::uint32_t oi = order[a.i], oj = order[a.j];
    const bool swapped = oi > oj;
    const auto& x = spring.at(swapped ? std::make_pair(oj, oi) : std::make_pair(oi, oj));
    if (!swapped && a.xi == x) ++same;
    else if (swapped && a.xi[0] == -x[0] && a.xi[1] == -x[1] && a.xi[2] == -x[2]) ++negated;
    else ++wrong;
  }
  CHECK(wrong == 0);
  CHECK(same > 100);
  CHECK(negated > 100);
  CHECK(list.firstAsJ() == fresh.firstAsJ());
  CHECK(list.asJ() == fresh.asJ());
  CHECK(to[order[57]] == 57);
}

TEST_CASE("A renumbering engine follows the trajectory of one that does not, to round-off", "[dem][neighbors]") {
  ChuteSpec cs;
  cs.L = 8.0;
  cs.W = 4.0;
  cs.H = 3.0;
  const Chute c = buildChute(cs);
  auto run = [&](bool renumber) {
    DemSettings ds;
    ds.box = c.box;
    ds.lossBelowZ = -1.6;
    ds.renumberSpheres = renumber;
    ds.gravity = {std::sin(0.7), 0.0, -std::cos(0.7)};  // 40 deg: the column falls and shears
    DemEngine e(c.particles, ds);
    e.run(40000);
    return std::make_pair(e.particlesInOriginalOrder(), e.origin());
  };
  const auto [plain, o1] = run(false);
  const auto [renumbered, o2] = run(true);
  std::size_t moved = 0;
  for (std::size_t k = 0; k < o2.size(); ++k) {
    CHECK(o1[k] == k);
    moved += o2[k] != k;
  }
  CHECK(moved > plain.size() / 2);  // the rained column was reordered
  double dx = 0.0, dv = 0.0, vmax = 0.0;
  for (std::size_t k = 0; k < plain.size(); ++k) {
    dx = std::max({dx, std::fabs(plain.x[k] - renumbered.x[k]), std::fabs(plain.z[k] - renumbered.z[k])});
    dv = std::max({dv, std::fabs(plain.vx[k] - renumbered.vx[k]), std::fabs(plain.vz[k] - renumbered.vz[k])});
    vmax = std::max(vmax, std::fabs(plain.vz[k]));
  }
  INFO("largest difference: position " << dx << " d, velocity " << dv << " of " << vmax << " sqrt(gd)");
  CHECK(vmax > 1.0);
  CHECK(dx < 1e-9);  // measured 1.8e-11 (the sums of forces in another order; a wrong spring would give 1e-3)
  CHECK(dv < 1e-7);  // measured 6.9e-10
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


TEST_CASE("The base lattice follows the no-hole rule without a seam", "[dem][chute]") {
  ChuteSpec s;
  s.H = 2.0;
  const Chute c = buildChute(s);
  CHECK(c.nx == 12);  // docs/physics.md §2: AR 1 keeps 12 x 3 at 20 d x 5 d
  CHECK(c.ny == 3);
  CHECK(c.nx * c.ax == Approx(20.0));
  CHECK(c.ny * c.ay == Approx(5.0));
  // Across the periodic edge the spacing is the same as inside: no seam.
  const auto& p = c.particles;
  CHECK(p.x[0] + c.box.Lx - p.x[static_cast<std::size_t>(c.nx - 1)] == Approx(c.ax));
  // A sphere of the smallest diameter cannot pass between four base spheres.
  CHECK(0.5 * std::sqrt(c.ax * c.ax + c.ay * c.ay) < 0.8 + 0.45);
  // Base tops at z = 0.
  CHECK(p.z[0] + p.radius[0] == Approx(0.0));
  const double count = 0.58 * 20.0 * 5.0 * 2.0 / (3.14159265 / 6.0 * (1.1 * 1.1 * 1.1 * 1.1 - 0.9 * 0.9 * 0.9 * 0.9) / (4 * 0.2));
  CHECK(static_cast<double>(c.flowing()) == Approx(count).epsilon(0.01));
}

TEST_CASE("A rained pile settles at theta = 0 and comes to rest on the base", "[dem][chute]") {
  ChuteSpec s;
  s.L = 8.0;
  s.W = 5.0;
  s.H = 4.0;
  Chute c = buildChute(s);
  DemSettings ds = softChuteSettings(c);
  DemEngine e(c.particles, ds);
  const std::size_t flowing = c.flowing();
  double ke = 1e9;
  int settledChecks = 0;
  while (e.time() < 60.0 && settledChecks < 3) {
    e.run(2000);
    ke = e.kineticEnergy() / static_cast<double>(flowing);
    settledChecks = ke < 1e-6 ? settledChecks + 1 : 0;
  }
  INFO("kinetic energy per particle " << ke << " at t = " << e.time());
  CHECK(ke < 1e-6);
  const double h = layerThickness(c, e.particles());
  // The count comes from the preset packing fraction 0.58 (measured on thick layers). A layer
  // this thin settles to h = 2<z> of 3.39-3.42 d (two builds, baseline and FMA: the rain is
  // chaotic), not 4: the first layer nestles into the base's pockets, below the datum's
  // z = r. Hence the recorded, measured H (docs/physics.md §2).
  CHECK(h == Approx(3.4).epsilon(0.05));
  // Spheres nestle in the pockets between base spheres (centre down to -0.38 d for d = 0.9)
  // but none passes through.
  for (std::size_t i = c.baseCount; i < e.particles().size(); ++i) REQUIRE(e.particles().z[i] > -0.39);
}

TEST_CASE("Stiff and thin: k_n = 1e7 at its safe dt and an H = 2 d layer through the 60 deg phase", "[dem][chute]") {
  for (const double kn : {7.5e5, 1e7}) {
    ChuteSpec s;
    s.L = 6.0;
    s.W = 4.0;
    s.H = 2.0;
    Chute c = buildChute(s);
    DemSettings ds;
    ds.box = c.box;
    ds.contact.kn = ds.contact.kt = kn;
    ds.dt = 6.26e-5 * std::sqrt(7.5e5 / kn);  // the paper's t_c/dt
    ds.lossBelowZ = -1.6;
    DemEngine e(c.particles, ds);
    CHECK_FALSE(e.coarseStep());
    e.run(static_cast<long>(8.0 / ds.dt));  // rain onto the base
    e.setGravity(tiltedGravity(60.0));
    double maxKE = 0.0;
    for (int k = 0; k < 20; ++k) {
      e.run(static_cast<long>(0.1 / ds.dt));  // 2 tau at 60 deg
      maxKE = std::max(maxKE, e.kineticEnergy() / static_cast<double>(c.flowing()));
      REQUIRE(e.maxOverlapSeen() < 0.05);
    }
    INFO("k_n " << kn << ": kinetic energy per particle " << maxKE);
    // Bounded: below free fall along the slope for 2 tau, (g sin 60 * 2)^2 / 2 = 6 m g d.
    CHECK(maxKE < 6.0);
    CHECK(maxKE > 0.01);  // and it does flow
  }
}

#include <limits>
#include <tuple>
#include <omp.h>

TEST_CASE("The force loop is bit-for-bit reproducible and independent of the thread count", "[dem][threads]") {
  // threshold 0 puts the force loop on threads: the spheres in one contiguous part per thread
  // (owner computes, crossing pairs first), or, with contact forces recorded, every pair into a
  // slot and a gather per sphere; the maximum keeps one thread's loop, which sums each
  // particle's forces in registers over its run of pairs.
  auto runWith = [](int threads, long threshold = 0, bool record = false, bool renumber = false) {
    omp_set_num_threads(threads);
    ChuteSpec s;
    s.L = 8.0;
    s.W = 4.0;
    s.H = 3.0;
    const Chute c = buildChute(s);
    DemSettings ds;
    ds.box = c.box;
    ds.lossBelowZ = -1.6;
    ds.parallelPairThreshold = threshold;
    ds.renumberSpheres = renumber;
    DemEngine e(c.particles, ds);
    e.setRecordContactForces(record);
    e.run(20000);
    return std::make_pair(e.particles(), e.collisions());
  };
  const int saved = omp_get_max_threads();
  const auto [a, na] = runWith(1);
  const auto [b, nb] = runWith(2);
  const auto [c, nc] = runWith(1);
  const auto [serial, ns] = runWith(1, std::numeric_limits<long>::max());
  const auto [three, n3] = runWith(3);
  const auto [recorded, nr] = runWith(2, 0, true);
  // Renumbered in cell order at every list build: the order is the positions', not the threads'.
  const auto [sorted1, s1] = runWith(1, std::numeric_limits<long>::max(), false, true);
  const auto [sorted2, s2] = runWith(2, 0, false, true);
  const auto [sorted3, s3] = runWith(3, 0, false, true);
  omp_set_num_threads(saved);
  CHECK(sorted1.x == sorted2.x);
  CHECK(sorted1.fz == sorted2.fz);
  CHECK(sorted1.wy == sorted2.wy);
  CHECK(sorted1.x == sorted3.x);
  CHECK(sorted1.tz == sorted3.tz);
  CHECK(s1 == s2);
  CHECK(s1 == s3);
  CHECK(sorted1.x != serial.x);  // it did renumber
  CHECK(a.x == b.x);
  CHECK(a.z == b.z);
  CHECK(a.wy == b.wy);
  CHECK(a.vx == c.vx);
  CHECK(serial.x == b.x);
  CHECK(serial.vz == b.vz);
  CHECK(serial.wy == b.wy);
  CHECK(serial.fx == b.fx);
  CHECK(serial.tz == b.tz);
  CHECK(serial.x == three.x);
  CHECK(serial.fz == three.fz);
  CHECK(serial.ty == three.ty);
  CHECK(serial.x == recorded.x);
  CHECK(serial.fx == recorded.fx);
  CHECK(serial.tz == recorded.tz);
  // Contacts that begin are counted once whichever part evaluates them.
  CHECK(ns > 0);
  CHECK(nb == ns);
  CHECK(n3 == ns);
  CHECK(nr == ns);
}

TEST_CASE("A team given fewer threads than its parts (a nested region) runs the same steps, bit for bit", "[dem][threads]") {
  // Inside an active parallel region with one active level allowed, the engine's region gets one
  // thread while omp_get_max_threads() still asks for two parts: its barriers must count the
  // threads it got (before, the step waited forever for a second thread).
  auto runWith = [](bool nested) {
    ChuteSpec s;
    s.L = 8.0;
    s.W = 4.0;
    s.H = 3.0;
    const Chute c = buildChute(s);
    DemSettings ds;
    ds.box = c.box;
    ds.lossBelowZ = -1.6;
    ds.parallelPairThreshold = nested ? 0 : std::numeric_limits<long>::max();
    DemEngine e(c.particles, ds);
    int team = 0;
    if (nested) {
#pragma omp parallel num_threads(2)
      {
#pragma omp single
        {
          e.run(20000);
#pragma omp parallel
          team = omp_get_num_threads();
        }
      }
    } else {
      e.run(20000);
    }
    return std::make_tuple(e.particles(), e.collisions(), team);
  };
  const int savedThreads = omp_get_max_threads(), savedLevels = omp_get_max_active_levels();
  omp_set_num_threads(2);
  omp_set_max_active_levels(1);
  const auto [one, n1, t1] = runWith(false);
  const auto [nested, n2, t2] = runWith(true);
  omp_set_max_active_levels(savedLevels);
  omp_set_num_threads(savedThreads);
  CHECK(t2 == 1);  // the engine's own region was given a single thread
  CHECK(n1 > 0);
  CHECK(n2 == n1);
  CHECK(one.x == nested.x);
  CHECK(one.wy == nested.wy);
  CHECK(one.fz == nested.fz);
}

namespace {

/// The flows of the list tests: a 6 x 4 d chute rained 3 d deep, soft contacts, the spheres
/// renumbered at every list build.
std::pair<Chute, DemSettings> smallRenumberedChute() {
  ChuteSpec cs;
  cs.L = 6.0;
  cs.W = 4.0;
  cs.H = 3.0;
  Chute c = buildChute(cs);
  DemSettings ds = softChuteSettings(c);
  ds.renumberSpheres = true;
  return {std::move(c), ds};
}

}  // namespace

TEST_CASE("The list's test moves with the flow: a uniform drift or a simple shear keeps the list, a sheared chute flow keeps every contact in it", "[dem][neighbors]") {
  SECTION("a gas drifting as one keeps its first list over many skins") {
    Particles p;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        for (int c = 0; c < 3; ++c) p.add(2.0 * a + 0.5, 2.0 * b + 0.5, 2.0 * c + 0.5, 1.0, false);
    p.vx.assign(p.size(), 1.0);
    p.vy.assign(p.size(), 0.5);
    DemSettings s;
    s.box = {6.0, 6.0, 6.0};
    s.gravity = {0.0, 0.0, 0.0};
    s.dt = 1e-4;
    DemEngine e(p, s);
    e.run(6000);  // 0.67 d of travel: 13 half-skins, at each of which the plain displacement test rebuilt
    CHECK(e.neighbors().rebuilds() == 1);
    CHECK(e.particles().x[0] == Approx(1.1).margin(1e-9));
  }
  SECTION("a gas in simple shear keeps its list until the shear alone could close a skin") {
    Particles p;
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        for (int c = 0; c < 4; ++c) p.add(2.0 * a + 0.5, 2.0 * b + 0.5, 2.0 * c + 0.5, 1.0, false);
    for (std::size_t i = 0; i < p.size(); ++i) p.vx[i] = 0.5 * p.z[i];  // shear rate 0.5
    DemSettings s;
    s.box = {8.0, 8.0, 0.0};
    s.gravity = {0.0, 0.0, 0.0};
    s.dt = 1e-4;
    DemEngine e(p, s);
    // The frame follows the shear exactly, so only its bound counts: two neighbours 2 r_max + D
    // apart in z separate by 0.5 t (1 + D); a build is due once (0.1 (1 - 0.5 t) - 0.5 t) / 2 = 0,
    // t = 0.18 tau. A frame without shear rebuilds after 0.1 / 3 = 0.03 tau (0 to 3 d/tau).
    e.run(1700);
    CHECK(e.neighbors().rebuilds() == 1);
    e.run(300);
    CHECK(e.neighbors().rebuilds() == 2);
  }
  SECTION("a chute flow at 60 deg: every touching pair is in the list, though spheres move past skin/2") {
    const auto [c, ds] = smallRenumberedChute();
    DemEngine e(c.particles, ds);
    e.run(static_cast<long>(6.0 / ds.dt));  // rain onto the base
    e.setGravity(tiltedGravity(60.0));
    e.run(static_cast<long>(1.0 / ds.dt));  // flowing
    double farthest = 0.0;  // the largest displacement from a list's reference the list survived
    long missing = 0, checked = 0;
    const long built = e.neighbors().rebuilds();
    for (int k = 0; k < 3000; ++k) {
      e.run(1);
      const Particles& q = e.particles();
      const NeighborList& list = e.neighbors();
      std::set<std::pair<std::uint32_t, std::uint32_t>> held;
      for (const auto& pr : list.pairs()) held.insert({pr.i, pr.j});
      for (const auto& pr : bruteForcePairs(q, ds.box, 0.0)) {
        if (q.fixed(pr.first) && q.fixed(pr.second)) continue;
        ++checked;
        missing += held.count({std::min(pr.first, pr.second), std::max(pr.first, pr.second)}) == 0 ? 1 : 0;
      }
      for (std::size_t i = 0; i < q.size(); ++i) {
        if (q.fixed(i)) continue;
        const double dx = Box::wrap(q.x[i] - list.referenceX()[i], ds.box.Lx), dy = Box::wrap(q.y[i] - list.referenceY()[i], ds.box.Ly),
                     dz = q.z[i] - list.referenceZ()[i];
        farthest = std::max(farthest, std::sqrt(dx * dx + dy * dy + dz * dz));
      }
    }
    INFO("touching pairs checked " << checked << ", list builds " << e.neighbors().rebuilds() - built << ", farthest " << farthest << " d");
    CHECK(checked > 100000);
    CHECK(missing == 0);
    CHECK(farthest > 0.6 * ds.skin);  // the plain test would have rebuilt at 0.5 skin
    CHECK(e.neighbors().rebuilds() - built >= 2);  // several of the list's lifetimes
  }
}

TEST_CASE("The near lists change no bit: a chute flow screened through them equals one screened pair by pair", "[dem][neighbors][threads]") {
  // A flow at 60 deg: spheres close the near skin's gaps every few steps, so pairs leave and join
  // the near lists all the time; a pair missing from one while it touched would change the forces.
  auto runWith = [](double nearSkin, int threads) {
    omp_set_num_threads(threads);
    auto [c, ds] = smallRenumberedChute();
    ds.nearSkin = nearSkin;
    ds.parallelPairThreshold = 0;
    DemEngine e(c.particles, ds);
    e.run(static_cast<long>(3.0 / ds.dt));  // rain onto the base
    e.setGravity(tiltedGravity(60.0));
    e.run(static_cast<long>(1.5 / ds.dt));  // flowing
    return std::make_tuple(e.particles(), e.collisions(), e.nearListBuilds(), e.neighbors().rebuilds());
  };
  const int saved = omp_get_max_threads();
  const auto [all, nAll, nearAll, listAll] = runWith(0.0, 1);
  const auto [near1, n1, builds1, list1] = runWith(0.02, 1);
  const auto [near2, n2, builds2, list2] = runWith(0.02, 2);
  omp_set_num_threads(saved);
  INFO("list builds " << list1 << ", near builds " << builds1 << " (1 thread), " << builds2 << " (2 threads)");
  CHECK(nearAll == 0);
  CHECK(builds1 > 3 * list1);  // the near lists turned over many times within each list
  CHECK(builds2 > 3 * list2);
  CHECK(nAll > 0);
  CHECK(n1 == nAll);
  CHECK(n2 == nAll);
  CHECK(near1.x == all.x);
  CHECK(near1.vz == all.vz);
  CHECK(near1.wy == all.wy);
  CHECK(near1.fx == all.fx);
  CHECK(near1.tz == all.tz);
  CHECK(near2.x == all.x);
  CHECK(near2.fz == all.fz);
  CHECK(near2.ty == all.ty);
}
