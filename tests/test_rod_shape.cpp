// Rod-like clumps (docs/physics.md §2): the P rule, the union's volume, mass and inertia against
// an independent Monte Carlo integration, C_x (paper Eq. 8); the NO_SQUISH rotation of a
// torque-free symmetric top against the analytic precession; the exact symmetric-top rotation
// the engine gives rods against the analytic motion, against NO_SQUISH as dt -> 0, lane by lane.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cstring>
#include <utility>
#include <cmath>
#include <numbers>
#include <random>

#include "granflow/dem/RigidRotation.hpp"
#include "granflow/dem/RodShape.hpp"

using namespace granflow::dem;

TEST_CASE("The P rule and the paper's convexity", "[dem][clump]") {
  CHECK(defaultSphereCount(1.0) == 1);
  CHECK(defaultSphereCount(1.1) == 2);
  CHECK(defaultSphereCount(1.5) == 2);
  CHECK(defaultSphereCount(1.7) == 3);
  CHECK(defaultSphereCount(2.0) == 3);
  CHECK(defaultSphereCount(2.5) == 4);
  CHECK(defaultSphereCount(3.0) == 5);  // the paper's P = 5 at AR = 3
  for (double ar : {1.5, 2.0, 2.5, 3.0}) CHECK(makeRodShape(ar).convexity == Approx(0.917).margin(5e-4));
  CHECK(makeRodShape(1.7).convexity > 0.917);  // s < r between the paper's points
  // An overridden P must keep s < 2r: 2 spheres cannot make AR 3.
  CHECK_THROWS_WITH(makeRodShape(3.0, 2), Catch::Contains("must stay below 2r"));
  CHECK_NOTHROW(makeRodShape(3.0, 9));  // the corrugation study: more, smaller-spaced spheres
}

TEST_CASE("Union mass, centre and inertia match an independent Monte Carlo integration", "[dem][clump]") {
  std::mt19937_64 rng(5);
  for (double ar : {1.1, 1.5, 1.7, 2.0, 3.0}) {
    const RodShape s = makeRodShape(ar);
    CHECK(s.volume == Approx(std::numbers::pi / 6.0).epsilon(1e-12));  // volume-equivalent to d
    CHECK(s.mass == Approx(1.0).epsilon(1e-12));
    CHECK(s.length == Approx(ar * 2.0 * s.radius).epsilon(1e-12));
    CHECK(s.convexity == Approx(1.0 - s.spacing * s.spacing / (12.0 * s.radius * s.radius)));
    // Monte Carlo over the bounding box: inside if inside any sphere.
    std::uniform_real_distribution<double> ux(-0.5 * s.length, 0.5 * s.length), ur(-s.radius, s.radius);
    const long n = 400000;
    double inside = 0.0, mx = 0.0, iax = 0.0, iperp = 0.0;
    for (long k = 0; k < n; ++k) {
      const double x = ux(rng), y = ur(rng), z = ur(rng);
      bool in = false;
      for (double c : s.centres) in = in || (x - c) * (x - c) + y * y + z * z < s.radius * s.radius;
      if (!in) continue;
      inside += 1.0;
      mx += x;
      iax += y * y + z * z;
      iperp += x * x + z * z;
    }
    const double box = s.length * 4.0 * s.radius * s.radius, density = 6.0 / std::numbers::pi;
    const double volume = box * inside / n;
    INFO("AR " << ar << ": P " << s.spheres);
    CHECK(volume == Approx(s.volume).epsilon(4e-3));
    CHECK(std::fabs(mx / inside) < 4e-3 * s.length);  // centre of mass at the middle
    CHECK(density * box * iax / n == Approx(s.inertiaAxial).epsilon(6e-3));
    CHECK(density * box * iperp / n == Approx(s.inertiaPerp).epsilon(6e-3));
    // Not the sum of the spheres' own inertias: overlaps are counted once.
    double sum = 0.0;
    for (double c : s.centres) sum += (s.mass / s.spheres) * (0.4 * s.radius * s.radius + c * c);
    if (s.spheres > 1) CHECK(std::fabs(sum - s.inertiaPerp) > 0.01 * s.inertiaPerp);
  }
  const RodShape sphere = makeRodShape(1.0);
  CHECK(sphere.radius == Approx(0.5));
  CHECK(sphere.inertiaAxial == Approx(0.1));  // 2/5 m r^2
  CHECK(sphere.inertiaPerp == Approx(0.1));
}

TEST_CASE("A torque-free symmetric top precesses as the analytic solution (NO_SQUISH)", "[dem][clump]") {
  const RodShape rod = makeRodShape(3.0);
  const Vector3 inertia{rod.inertiaAxial, rod.inertiaPerp, rod.inertiaPerp};  // body x = rod axis
  Quaternion q{1.0, 0.0, 0.0, 0.0};
  // Spin about the axis plus a tumble: L not along a principal axis.
  const Vector3 L0{rod.inertiaAxial * 3.0, rod.inertiaPerp * 0.7, 0.0};
  Vector3 L = L0;
  const double dt = 1e-3;
  const long steps = 100000;
  double energy0 = 0.0;
  {
    const Vector3 w = angularVelocity(q, L, inertia);
    energy0 = 0.5 * (w[0] * L[0] + w[1] * L[1] + w[2] * L[2]);
  }
  for (long k = 0; k < steps; ++k) freeRotation(q, L, inertia, dt);
  const double Lmag = std::sqrt(L0[0] * L0[0] + L0[1] * L0[1]);
  for (int i = 0; i < 3; ++i) CHECK(std::fabs(L[static_cast<std::size_t>(i)] - L0[static_cast<std::size_t>(i)]) < 1e-10 * Lmag);
  CHECK(std::fabs(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] - 1.0) < 1e-14);
  const Vector3 w = angularVelocity(q, L, inertia);
  // Energy is not a NO_SQUISH invariant; its error is bounded and O(dt^2) (measured 1.7e-8).
  CHECK(0.5 * (w[0] * L[0] + w[1] * L[1] + w[2] * L[2]) == Approx(energy0).epsilon(1e-7));
  // Analytic: the symmetry axis e_x precesses about L at |L| / I_perp, keeping its angle to L.
  const double t = dt * steps, rate = Lmag / rod.inertiaPerp;
  const Vector3 n{L0[0] / Lmag, L0[1] / Lmag, 0.0};
  const Vector3 e0{1.0, 0.0, 0.0};
  // Rodrigues rotation of e0 about n by rate * t.
  const double a = rate * t, c = std::cos(a), s = std::sin(a), nd = n[0] * e0[0] + n[1] * e0[1] + n[2] * e0[2];
  const Vector3 cr{n[1] * e0[2] - n[2] * e0[1], n[2] * e0[0] - n[0] * e0[2], n[0] * e0[1] - n[1] * e0[0]};
  Vector3 expect{};
  for (int i = 0; i < 3; ++i) {
    const auto u = static_cast<std::size_t>(i);
    expect[u] = e0[u] * c + cr[u] * s + n[u] * nd * (1.0 - c);
  }
  const Vector3 axis = rotateToSpace(q, {1.0, 0.0, 0.0});
  INFO("precession angle " << a << " rad after " << steps << " steps");
  for (int i = 0; i < 3; ++i) CHECK(axis[static_cast<std::size_t>(i)] == Approx(expect[static_cast<std::size_t>(i)]).margin(1e-5));
}

namespace {
// The analytic torque-free symmetric top (body x the axis): q(t) = (cos A, sin A n) q0 (cos B,
// sin B, 0, 0), A = |L| t / (2 I_perp) about n = L / |L|, B = (L . e)(1 / I_axial - 1 / I_perp) t / 2.
Quaternion symmetricTop(const Quaternion& q0, const Vector3& L, const Vector3& inertia, double t) {
  const double Lmag = std::sqrt(L[0] * L[0] + L[1] * L[1] + L[2] * L[2]);
  const Vector3 e = rotateToSpace(q0, {1.0, 0.0, 0.0});
  const double A = 0.5 * Lmag * t / inertia[1], B = 0.5 * (L[0] * e[0] + L[1] * e[1] + L[2] * e[2]) * (1.0 / inertia[0] - 1.0 / inertia[1]) * t;
  const auto mul = [](const Quaternion& a, const Quaternion& b) {
    return Quaternion{a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3], a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
                      a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1], a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
  };
  const double s = std::sin(A) / Lmag;
  return mul(mul({std::cos(A), s * L[0], s * L[1], s * L[2]}, q0), {std::cos(B), std::sin(B), 0.0, 0.0});
}
// |q - r| up to the sign (q and -q are one orientation).
double orientationDistance(const Quaternion& q, const Quaternion& r) {
  double plus = 0.0, minus = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    plus += (q[i] - r[i]) * (q[i] - r[i]);
    minus += (q[i] + r[i]) * (q[i] + r[i]);
  }
  return std::sqrt(std::min(plus, minus));
}
}  // namespace

TEST_CASE("The exact symmetric-top rotation follows the analytic motion, keeps L and the energy, and is NO_SQUISH's limit", "[dem][clump][rotation]") {
  const RodShape rod = makeRodShape(3.0);
  const Vector3 inertia{rod.inertiaAxial, rod.inertiaPerp, rod.inertiaPerp};
  const double h = std::sqrt(0.5);
  const Quaternion q0{h, 0.0, 0.5, 0.5};
  const Vector3 L{rod.inertiaAxial * 3.0, rod.inertiaPerp * 0.7, -rod.inertiaPerp * 0.4};  // spin and tumble
  const auto energy = [&](const Quaternion& q) {
    const Vector3 w = angularVelocity(q, L, inertia);
    return 0.5 * (w[0] * L[0] + w[1] * L[1] + w[2] * L[2]);
  };
  SECTION("100 000 steps of 1e-3 against the analytic motion (axis and spin about it)") {
    Quaternion q = q0;
    const double dt = 1e-3;
    const long steps = 100000;
    for (long k = 0; k < steps; ++k) symmetricFreeRotation(q, L, inertia, dt);
    const Quaternion exact = symmetricTop(q0, L, inertia, dt * steps);
    INFO("precession " << 0.5 * std::sqrt(L[0] * L[0] + L[1] * L[1] + L[2] * L[2]) * dt * steps / inertia[1] << " rad (half angle)");
    // Round-off of 1e5 steps only (NO_SQUISH is off by ~1e-6 here: the next section).
    CHECK(orientationDistance(q, exact) < 1e-10);
    CHECK(std::fabs(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] - 1.0) < 1e-14);
    CHECK(energy(q) == Approx(energy(q0)).epsilon(1e-12));
  }
  SECTION("NO_SQUISH converges to it at second order in dt") {
    // Ten time units at dt and dt / 2: NO_SQUISH's error against the exact rotation falls by
    // four, while the exact rotation itself does not depend on the step.
    const double t = 10.0;
    double error[2];
    for (int r = 0; r < 2; ++r) {
      const double dt = r == 0 ? 2e-2 : 1e-2;
      const long steps = std::lround(t / dt);
      Quaternion qs = q0, qe = q0;
      Vector3 Ls = L;
      for (long k = 0; k < steps; ++k) {
        freeRotation(qs, Ls, inertia, dt);
        symmetricFreeRotation(qe, L, inertia, dt);
      }
      CHECK(orientationDistance(qe, symmetricTop(q0, L, inertia, t)) < 1e-12);
      error[r] = orientationDistance(qs, qe);
    }
    INFO("NO_SQUISH's error at dt = 0.02 and 0.01: " << error[0] << ", " << error[1]);
    CHECK(error[0] > 1e-6);
    CHECK(error[0] / error[1] == Approx(4.0).epsilon(0.05));
  }
}

TEST_CASE("The exact symmetric-top rotation gives each body its own bits whatever its lane", "[dem][clump][rotation]") {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  const RodShape shapes[] = {makeRodShape(1.5), makeRodShape(3.0), makeRodShape(1.0)};
  std::array<Quaternion, kRotationLanes> q0;
  std::array<Vector3, kRotationLanes> L0, inertia;
  for (int j = 0; j < kRotationLanes; ++j) {
    const auto k = static_cast<std::size_t>(j);
    Quaternion q{u(rng), u(rng), u(rng), u(rng)};
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (double& c : q) c /= n;
    q0[k] = q;
    const RodShape& s = shapes[k % 3];
    inertia[k] = {s.inertiaAxial, s.inertiaPerp, s.inertiaPerp};
    // Lane 5 turns by ~0.1 rad a step, past the series' range (the libm branch).
    const double scale = j == 5 ? 150.0 : 0.05;
    L0[k] = {scale * u(rng), scale * u(rng), scale * u(rng)};
  }
  const auto halfAngle = [&](std::size_t k) {  // of the precession in one step
    return 0.5 * 1e-3 * std::sqrt(L0[k][0] * L0[k][0] + L0[k][1] * L0[k][1] + L0[k][2] * L0[k][2]) / inertia[k][1];
  };
  CHECK(halfAngle(5) > 0.02);
  CHECK(halfAngle(4) < 0.02);
  const double dt = 1e-3;
  RotationBlock B;
  for (int j = 0; j < kRotationLanes; ++j) {
    const auto k = static_cast<std::size_t>(kRotationLanes - 1 - j);  // lanes reversed
    B.set(j, q0[k], L0[k], inertia[k]);
  }
  symmetricFreeRotation(B, dt);
  for (int j = 0; j < kRotationLanes; ++j) {
    const auto k = static_cast<std::size_t>(kRotationLanes - 1 - j);
    INFO("body " << k << " in lane " << j);
    Quaternion alone = q0[k];
    symmetricFreeRotation(alone, L0[k], inertia[k], dt);
    Quaternion q;
    Vector3 L;
    B.get(j, q, L);
    CHECK(std::memcmp(&q, &alone, sizeof q) == 0);
    CHECK(std::memcmp(&L, &L0[k], sizeof L) == 0);  // untouched
    CHECK(orientationDistance(q, symmetricTop(q0[k], L0[k], inertia[k], dt)) < 1e-14);
  }
}

TEST_CASE("The block free rotation gives each body its own bits whatever its lane and neighbours", "[dem][clump]") {
  // Four different bodies; the last turns by ~0.1 rad in a step, past the series' range, so
  // its lane takes the libm branch while the others do not.
  const RodShape rod = makeRodShape(2.0), sphere = makeRodShape(1.0);
  const std::array<Vector3, 4> inertia{Vector3{rod.inertiaAxial, rod.inertiaPerp, rod.inertiaPerp},
                                       Vector3{sphere.inertiaAxial, sphere.inertiaPerp, sphere.inertiaPerp},
                                       Vector3{0.02, 0.07, 0.11}, Vector3{rod.inertiaAxial, rod.inertiaPerp, rod.inertiaPerp}};
  const double h = std::sqrt(0.5);
  const std::array<Quaternion, 4> q0{Quaternion{1.0, 0.0, 0.0, 0.0}, Quaternion{h, h, 0.0, 0.0},
                                     Quaternion{0.5, 0.5, 0.5, 0.5}, Quaternion{h, 0.0, 0.0, -h}};
  const std::array<Vector3, 4> L0{Vector3{0.01, 0.003, -0.002}, Vector3{-0.004, 0.02, 0.001},
                                  Vector3{0.0, -0.01, 0.03}, Vector3{2.0, 30.0, -20.0}};
  const double dt = 1e-3;
  auto rotated = [&](const std::array<int, 4>& lane) {  // body k in lane lane[k]
    RotationBlock B;
    for (int j = 0; j < kRotationLanes; ++j) B.set(j, q0[0], L0[0], inertia[0]);  // spare lanes: body 0
    for (int k = 0; k < 4; ++k) B.set(lane[static_cast<std::size_t>(k)], q0[static_cast<std::size_t>(k)], L0[static_cast<std::size_t>(k)], inertia[static_cast<std::size_t>(k)]);
    freeRotation(B, dt);
    std::array<std::pair<Quaternion, Vector3>, 4> out;
    for (int k = 0; k < 4; ++k) B.get(lane[static_cast<std::size_t>(k)], out[static_cast<std::size_t>(k)].first, out[static_cast<std::size_t>(k)].second);
    return out;
  };
  const auto ref = rotated({0, 1, 2, 3});
  for (const std::array<int, 4>& lanes : {std::array<int, 4>{3, 2, 1, 0}, std::array<int, 4>{1, 2, 3, 0}, std::array<int, 4>{2, 0, 3, 1},
                                           std::array<int, 4>{kRotationLanes - 1, kRotationLanes / 2, kRotationLanes / 2 - 1, 1}}) {
    const auto other = rotated(lanes);
    for (std::size_t k = 0; k < 4; ++k) {
      INFO("body " << k << " in lane " << lanes[k]);
      CHECK(std::memcmp(&ref[k], &other[k], sizeof(ref[k])) == 0);
    }
  }
  for (std::size_t k = 0; k < 4; ++k) {
    INFO("body " << k);
    Quaternion q = q0[k];
    Vector3 L = L0[k];
    freeRotation(q, L, inertia[k], dt);  // one body alone
    CHECK(std::memcmp(&q, &ref[k].first, sizeof q) == 0);
    CHECK(std::memcmp(&L, &ref[k].second, sizeof L) == 0);
    // A free rotation keeps |q| = 1 and the space-frame L (to round-off), and it did turn.
    CHECK(std::fabs(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] - 1.0) < 1e-15);
    const double Lmag = std::sqrt(L0[k][0] * L0[k][0] + L0[k][1] * L0[k][1] + L0[k][2] * L0[k][2]);
    for (std::size_t i = 0; i < 3; ++i) CHECK(std::fabs(L[i] - L0[k][i]) < 1e-14 * Lmag);
    CHECK(std::memcmp(&q, &q0[k], sizeof q) != 0);
  }
  // The fast body's first sub-rotation (about body z for dt / 2) turns it by (dt / 2) L_z /
  // (2 I_z) (p . P_3 q = 2 L_z): beyond the series' 0.02, the others' well within it.
  auto firstAngle = [&](std::size_t k) { return 0.25 * dt * rotateToBody(q0[k], L0[k])[2] / inertia[k][2]; };
  CHECK(std::fabs(firstAngle(3)) > 0.02);
  for (std::size_t k = 0; k < 3; ++k) CHECK(std::fabs(firstAngle(k)) < 0.02);
}
