// Rod-like clumps in the engine (docs/physics.md §2): end-on restitution, contacts of a rod lying
// on the base, the neighbour list against brute force, a free rod's angular momentum, and AR = 3
// rods through the 60 deg phase at smoke size.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <set>
#include <vector>

#include "granflow/dem/Chute.hpp"
#include "granflow/dem/DemEngine.hpp"

#include <omp.h>

using namespace granflow::dem;

namespace {

Quaternion aboutZ(double angle) { return {std::cos(0.5 * angle), 0.0, 0.0, std::sin(0.5 * angle)}; }

// Two AR = 3 rods on the x axis approaching end to end at relative speed 1.
double endOnRestitution(double dt) {
  const RodShape rod = makeRodShape(3.0);
  Particles p;
  Bodies b;
  b.add(p, rod, {0.0, 0.0, 0.0}, {1.0, 0.0, 0.0, 0.0});
  b.add(p, rod, {rod.length + 1e-3, 0.0, 0.0}, {1.0, 0.0, 0.0, 0.0});
  b.vx = {0.5, -0.5};
  DemSettings s;
  s.gravity = {0.0, 0.0, 0.0};
  s.dt = dt;
  DemEngine e(p, b, s);
  auto gap = [&] { return e.bodies()->x[1] - e.bodies()->x[0] - rod.length; };
  while (gap() > 0.0 || e.time() < 1e-3) e.step();
  while (gap() < 0.0) e.step();
  return e.bodies()->vx[1] - e.bodies()->vx[0];
}

// A small box of AR 2 rods rained loosely (a smoke-size chute), and the smoke preset's contact
// law on it; the tests set gravity, threads and renumbering themselves.
Chute smallAr2Chute() {
  ChuteSpec spec;
  spec.aspectRatio = 2.0;
  spec.L = 4.0;
  spec.W = 3.0;
  spec.H = 3.0;
  spec.packingFraction = 0.5;
  return buildChute(spec);
}
DemSettings smokeSettings(const Chute& c) {
  DemSettings s;
  s.box = c.box;
  s.contact.kn = s.contact.kt = 2e4;  // the smoke preset
  s.dt = 6.26e-5 * std::sqrt(7.5e5 / 2e4);
  s.lossBelowZ = -1.6;
  return s;
}

// n rods of the given shapes (body k: shapes[(7 k) % count]) in a periodic square of side L at
// random orientations, velocities and angular momenta, some near the periodic edges.
void addRandomRods(Bodies& b, Particles& p, const std::vector<RodShape>& shapes, int n, double L, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < n; ++k) {
    Quaternion q{u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5};
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (double& c : q) c /= norm;
    const double x = k % 4 == 0 ? L - 0.2 : L * u(rng), y = k % 5 == 0 ? 0.1 : L * u(rng);
    const std::size_t body = b.add(p, shapes[static_cast<std::size_t>(k * 7) % shapes.size()], {x, y, 3.0 * u(rng)}, q);
    b.vx[body] = u(rng) - 0.5; b.vy[body] = u(rng) - 0.5; b.vz[body] = u(rng) - 0.5;
    b.L[body] = {u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5};
  }
}

// Every sphere of p where its body's rigid motion puts it, inside the periodic square of side L,
// and with the same bits when the bodies are placed in ranges of 5 (other blocks and lanes, as
// the threads' ranges place them).
void checkRigidPlacement(const Bodies& b, const Particles& p, double L) {
  for (std::size_t c = 0; c < b.size(); ++c) {
    const Vector3 w = angularVelocity(b.q[c], b.L[c], b.inertia[c]);
    for (std::uint32_t k = 0; k < b.count[c]; ++k) {
      const std::size_t i = b.first[c] + k;
      const Vector3 r = rotateToSpace(b.q[c], b.offset[i - b.firstParticle]);
      INFO("body " << c << ", sphere " << k);
      CHECK(std::fabs(Box::wrap(p.x[i] - (b.x[c] + r[0]), L)) < 1e-12);
      CHECK(std::fabs(Box::wrap(p.y[i] - (b.y[c] + r[1]), L)) < 1e-12);
      CHECK(p.x[i] >= 0.0);
      CHECK(p.x[i] < L);
      CHECK(p.y[i] >= 0.0);
      CHECK(p.y[i] < L);
      CHECK(std::fabs(p.z[i] - (b.z[c] + r[2])) < 1e-12);
      CHECK(std::fabs(p.vx[i] - (b.vx[c] + w[1] * r[2] - w[2] * r[1])) < 1e-12);
      CHECK(std::fabs(p.vy[i] - (b.vy[c] + w[2] * r[0] - w[0] * r[2])) < 1e-12);
      CHECK(std::fabs(p.vz[i] - (b.vz[c] + w[0] * r[1] - w[1] * r[0])) < 1e-12);
      CHECK(std::fabs(p.wx[i] - w[0]) + std::fabs(p.wy[i] - w[1]) + std::fabs(p.wz[i] - w[2]) < 1e-12);
    }
  }
  Particles q = p;
  for (std::size_t b0 = 0; b0 < b.size(); b0 += 5) b.placeSpheres(b0, std::min<std::size_t>(b0 + 5, b.size()), q, L, L);
  CHECK(q.x == p.x);
  CHECK(q.y == p.y);
  CHECK(q.z == p.z);
  CHECK(q.vx == p.vx);
  CHECK(q.vy == p.vy);
  CHECK(q.vz == p.vz);
  CHECK(q.wx == p.wx);
  CHECK(q.wy == p.wy);
  CHECK(q.wz == p.wz);
}

}  // namespace

TEST_CASE("Two rods colliding end-on rebound with e = 0.56", "[dem][clump]") {
  CHECK(endOnRestitution(6.26e-6) == Approx(0.56).epsilon(0.01));
  CHECK(endOnRestitution(6.26e-5) == Approx(0.56).epsilon(0.03));
}

TEST_CASE("A free rod keeps its angular momentum in the engine", "[dem][clump]") {
  const RodShape rod = makeRodShape(2.0);
  Particles p;
  Bodies b;
  b.add(p, rod, {5.0, 5.0, 5.0}, aboutZ(0.3));
  b.L[0] = {0.02, -0.05, 0.11};
  DemSettings s;
  s.gravity = {0.0, 0.0, 0.0};
  DemEngine e(p, b, s);
  const Vector3 L0 = e.bodies()->L[0];
  e.run(100000);
  const double mag = std::sqrt(L0[0] * L0[0] + L0[1] * L0[1] + L0[2] * L0[2]);
  for (int k = 0; k < 3; ++k) CHECK(std::fabs(e.bodies()->L[0][static_cast<std::size_t>(k)] - L0[static_cast<std::size_t>(k)]) < 1e-10 * mag);
}

TEST_CASE("A rod lying flat on the base has one contact per base sphere under it", "[dem][clump]") {
  ChuteSpec spec;
  spec.aspectRatio = 3.0;
  spec.H = 0.5;
  Chute c = buildChute(spec);
  CHECK(c.nx == 25);  // docs/physics.md §2: AR 3 becomes 25 x 6
  CHECK(c.ny == 6);
  // One rod along x over a base row, centred between two base spheres, just above contact.
  Particles p;
  for (std::size_t i = 0; i < c.baseCount; ++i) p.add(c.particles.x[i], c.particles.y[i], c.particles.z[i], 1.6, true);
  Bodies b;
  const double x0 = c.particles.x[3] + 0.5 * c.ax, y0 = c.particles.y[3];
  b.add(p, c.shape, {x0, y0, c.shape.radius + 0.3}, {1.0, 0.0, 0.0, 0.0});
  DemSettings s;
  s.box = c.box;
  s.contact.kn = s.contact.kt = 2e5;
  s.dt = 1.2e-4;
  s.lossBelowZ = -1.6;
  DemEngine e(p, b, s);
  e.run(static_cast<long>(10.0 / s.dt));  // drop and settle
  std::set<std::uint32_t> touchedBase;
  int contacts = 0;
  for (const auto& pr : e.neighbors().pairs())
    if (pr.touching) {
      ++contacts;
      touchedBase.insert(pr.i < c.baseCount ? pr.i : pr.j);
    }
  int under = 0;
  for (std::size_t i = 0; i < c.baseCount; ++i)
    if (std::fabs(Box::wrap(c.particles.x[i] - x0, c.box.Lx)) < 0.5 * c.shape.length && std::fabs(c.particles.y[i] - y0) < 1e-9) ++under;
  INFO("rod length " << c.shape.length << ", base spacing " << c.ax);
  CHECK(under == 2);
  CHECK(contacts == under);  // history keyed by sub-sphere pair: two contacts, not one body pair
  CHECK(static_cast<int>(touchedBase.size()) == under);
  CHECK(e.kineticEnergy() < 1e-8);
}

TEST_CASE("The Verlet list of rods equals brute force on periodic configurations", "[dem][clump][neighbors]") {
  std::mt19937_64 rng(9);
  const RodShape rod = makeRodShape(2.5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 4; ++trial) {
    Particles p;
    Bodies b;
    const double L = 8.0;
    for (int k = 0; k < 120; ++k) b.add(p, rod, {L * u(rng), L * u(rng), L * u(rng)}, aboutZ(6.28 * u(rng)));
    b.placeSpheres(0, b.size(), p, L, L);
    const Box box{L, L, L};
    NeighborList list(box, 0.1);
    list.build(p);
    std::set<std::pair<std::uint32_t, std::uint32_t>> got, want;
    for (const auto& pr : list.pairs()) got.insert({pr.i, pr.j});
    for (const auto& pr : bruteForcePairs(p, box, 0.1)) want.insert(pr);
    CHECK(got == want);
    for (const auto& pr : got) REQUIRE_FALSE(p.sameBody(pr.first, pr.second));  // no intra-clump pairs
  }
}

TEST_CASE("AR = 3 rods rain onto the base and go through the 60 deg phase without loss (smoke size)", "[dem][clump][chute]") {
  ChuteSpec spec;
  spec.aspectRatio = 3.0;
  spec.L = 5.0;  // in l_a
  spec.W = 3.0;
  spec.H = 3.0;
  spec.packingFraction = 0.5;
  const Chute c = buildChute(spec);
  REQUIRE(c.bodies);
  CHECK(c.shape.spheres == 5);
  DemSettings s;
  s.box = c.box;
  s.contact.kn = s.contact.kt = 2e4;  // the smoke preset
  s.dt = 6.26e-5 * std::sqrt(7.5e5 / 2e4);
  s.lossBelowZ = -1.6;
  auto e = startEngine(c.particles, c.bodies, s);
  e->run(static_cast<long>(14.0 / s.dt));  // rain in
  const double h0 = layerThickness(c, *e);
  INFO("h after the rain " << h0 << ", KE per rod " << e->kineticEnergy() / static_cast<double>(c.flowing()));
  CHECK(h0 > 1.5);
  CHECK(h0 < 6.0);
  CHECK(e->kineticEnergy() / static_cast<double>(c.flowing()) < 0.1);
  e->setGravity(tiltedGravity(60.0));
  double maxKE = 0.0;
  for (int k = 0; k < 20; ++k) {
    e->run(static_cast<long>(0.1 / s.dt));  // 2 tau at 60 deg
    maxKE = std::max(maxKE, e->kineticEnergy() / static_cast<double>(c.flowing()));
    REQUIRE(e->maxOverlapSeen() < 0.05);
  }
  INFO("KE per rod " << maxKE << ", mean u " << meanVelocity(c, *e));
  CHECK(maxKE < 6.0);  // below free fall along the slope for 2 tau
  CHECK(meanVelocity(c, *e) > 0.05);
  for (double z : e->bodies()->z) REQUIRE(z > -0.5);  // none through the base
}

TEST_CASE("Rods: the threaded force loop is bit-identical to one thread", "[dem][clump][threads]") {
  // AR 2 rods raining onto the base and tilted to 60 deg: the owner-computes parts cut through
  // rods (a rod's spheres may lie in two parts), and the pairs between parts are the most.
  auto runWith = [](int threads, bool renumber = false) {
    omp_set_num_threads(threads);
    const Chute c = smallAr2Chute();
    DemSettings s = smokeSettings(c);
    s.parallelPairThreshold = threads > 1 ? 0 : std::numeric_limits<long>::max();
    s.renumberSpheres = renumber;
    auto e = startEngine(c.particles, c.bodies, s);
    e->run(static_cast<long>(4.0 / s.dt));
    e->setGravity(tiltedGravity(60.0));
    e->run(static_cast<long>(1.0 / s.dt));
    return std::make_pair(e->bodies()->x, e->bodies()->L);
  };
  const int saved = omp_get_max_threads();
  const auto one = runWith(1), two = runWith(2), three = runWith(3);
  // Renumbered by body at every list build: the order is the positions', not the threads'.
  const auto sorted1 = runWith(1, true), sorted2 = runWith(2, true), sorted3 = runWith(3, true);
  omp_set_num_threads(saved);
  CHECK(one.first == two.first);
  CHECK(one.second == two.second);
  CHECK(one.first == three.first);
  CHECK(one.second == three.second);
  CHECK(sorted1.first == sorted2.first);
  CHECK(sorted1.second == sorted2.second);
  CHECK(sorted1.first == sorted3.first);
  CHECK(sorted1.second == sorted3.second);
  CHECK(sorted1.first != one.first);  // it did renumber
}

TEST_CASE("Rods renumbered by body follow the trajectory of rods that are not, to round-off", "[dem][clump][neighbors]") {
  const Chute c = smallAr2Chute();
  auto run = [&](bool renumber) {
    DemSettings s = smokeSettings(c);
    s.renumberSpheres = renumber;
    s.gravity = tiltedGravity(40.0);
    auto e = startEngine(c.particles, c.bodies, s);
    e->run(static_cast<long>(3.0 / s.dt));
    return e;
  };
  const auto plain = run(false), renumbered = run(true);
  const auto [p, b] = plain->inOriginalOrder();
  const auto [q, r] = renumbered->inOriginalOrder();
  REQUIRE(b.has_value());
  REQUIRE(r.has_value());
  std::size_t moved = 0;
  for (std::size_t k = 0; k < r->size(); ++k) moved += renumbered->bodyOrigin()[k] != k;
  CHECK(moved > r->size() / 2);
  // Back in the original order the layout is the chute's: the same sphere ranges, offsets and bodies.
  CHECK(r->first == b->first);
  CHECK(r->count == b->count);
  CHECK(q.body == p.body);
  CHECK(q.radius == p.radius);
  double dx = 0.0, dL = 0.0, vmax = 0.0;
  for (std::size_t k = 0; k < b->size(); ++k) {
    dx = std::max({dx, std::fabs(b->x[k] - r->x[k]), std::fabs(b->z[k] - r->z[k])});
    for (int a = 0; a < 3; ++a) dL = std::max(dL, std::fabs(b->L[k][static_cast<std::size_t>(a)] - r->L[k][static_cast<std::size_t>(a)]));
    vmax = std::max(vmax, std::fabs(b->vx[k]));
  }
  for (std::size_t k = 0; k < p.size(); ++k) dx = std::max(dx, std::fabs(p.x[k] - q.x[k]));
  INFO("largest difference: position " << dx << " d, angular momentum " << dL << "; largest u " << vmax);
  CHECK(vmax > 0.5);
  CHECK(dx < 1e-9);
  CHECK(dL < 1e-7);
  // The renumbered engine's own spheres are where its bodies put them.
  const Particles& own = renumbered->particles();
  const Bodies& B = *renumbered->bodies();
  for (std::size_t k = 0; k < B.size(); ++k)
    for (std::uint32_t m = 0; m < B.count[k]; ++m) CHECK(own.body[B.first[k] + m] == static_cast<std::int32_t>(k));
}

TEST_CASE("Spheres are placed from their bodies in blocks: mixed shapes, long rods and any range give each body's rigid motion", "[dem][clump][rotation]") {
  // Rods of 2, 5 and 11 spheres (the last longer than one placement pass), 37 bodies (blocks
  // with spare lanes), random orientations and angular momenta, some near the periodic edges.
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::vector<RodShape> shapes{makeRodShape(1.5), makeRodShape(3.0), makeRodShape(6.0)};
  REQUIRE(shapes[2].spheres > 8);
  const double L = 7.0;
  Particles p;
  Bodies b;
  addRandomRods(b, p, shapes, 37, L, rng);
  // Rods take their own frames and placement along the axis; spheres off the axis the general ones.
  const bool general = GENERATE(false, true);
  if (general) {
    b.offset[0][1] = 0.05;
    b.offset[7][2] = -0.03;
  }
  REQUIRE(b.areRods() == !general);
  b.placeSpheres(0, b.size(), p, L, L);
  checkRigidPlacement(b, p, L);
  // The forces gathered along the rods' axes are those gathered by minimum-image lever arms.
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.fx[i] = u(rng) - 0.5; p.fy[i] = u(rng) - 0.5; p.fz[i] = u(rng) - 0.5;
    p.tx[i] = u(rng) - 0.5; p.ty[i] = u(rng) - 0.5; p.tz[i] = u(rng) - 0.5;
  }
  if (!general) {
    Bodies byAxis = b;
    b.gatherForces(0, b.size(), p, L, L);
    REQUIRE(b.uniformCount(0, b.size()) == 0);  // mixed shapes: the general loop
    byAxis.gatherRodForces(0, b.size(), p, b.uniformCount(0, b.size()));
    for (std::size_t c = 0; c < b.size(); ++c) {
      INFO("body " << c);
      CHECK(std::fabs(byAxis.fx[c] - b.fx[c]) + std::fabs(byAxis.fy[c] - b.fy[c]) + std::fabs(byAxis.fz[c] - b.fz[c]) < 1e-12);
      for (std::size_t k = 0; k < 3; ++k) CHECK(byAxis.torque[c][k] == Approx(b.torque[c][k]).margin(1e-12));
      CHECK(std::fabs(b.torque[c][0]) + std::fabs(b.torque[c][1]) + std::fabs(b.torque[c][2]) > 0.1);
    }
  }
}

TEST_CASE("Rods of one shape are placed and gathered in vector lanes: each body's rigid motion, the same bits for any range", "[dem][clump][rotation]") {
  // 2, 3 and 5 spheres per rod (AR 1.5, 2, 3), 37 bodies (blocks with spare lanes, a scalar
  // remainder), some near the periodic edges.
  const double ar = GENERATE(1.5, 2.0, 3.0);
  const RodShape shape = makeRodShape(ar);
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double L = 7.0;
  Particles p;
  Bodies b;
  addRandomRods(b, p, {shape}, 37, L, rng);
  REQUIRE(b.uniformCount(0, b.size()) == static_cast<std::uint32_t>(shape.spheres));
  REQUIRE(b.areRods());
  b.placeSpheres(0, b.size(), p, L, L);
  checkRigidPlacement(b, p, L);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.fx[i] = u(rng) - 0.5; p.fy[i] = u(rng) - 0.5; p.fz[i] = u(rng) - 0.5;
    p.tx[i] = u(rng) - 0.5; p.ty[i] = u(rng) - 0.5; p.tz[i] = u(rng) - 0.5;
  }
  Bodies general = b, lanes = b, ranges = b;
  general.gatherRodForces(0, b.size(), p, 0);
  lanes.gatherRodForces(0, b.size(), p, b.uniformCount(0, b.size()));
  // the threads' ranges: every body once, at another place in its block
  for (std::size_t b0 = 0; b0 < b.size(); b0 += 7) ranges.gatherRodForces(b0, std::min<std::size_t>(b0 + 7, b.size()), p, b.uniformCount(0, b.size()));
  CHECK(lanes.fx == general.fx);
  CHECK(lanes.fy == general.fy);
  CHECK(lanes.fz == general.fz);
  CHECK(lanes.torque == general.torque);
  CHECK(ranges.fx == general.fx);
  CHECK(ranges.torque == general.torque);
  CHECK(std::fabs(general.torque[3][0]) + std::fabs(general.torque[3][1]) + std::fabs(general.torque[3][2]) > 0.1);
  // A body whose spheres are not where the layout says is not uniform.
  Bodies moved = b;
  std::swap(moved.first[0], moved.first[1]);
  CHECK(moved.uniformCount(0, moved.size()) == 0);
}
