#include "granflow/dem/Chute.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace granflow::dem {

namespace {

// The number of flowing bodies from the target thickness. Spheres: N <d^3> pi/6 = phi L W H
// (d uniform in [dMin, dMax]); rods: phi Lx Ly H / (pi/6), Lx, Ly in d.
std::size_t flowingCount(const ChuteSpec& s, const RodShape& shape) {
  if (s.aspectRatio > 1.0)
    return static_cast<std::size_t>(std::llround(s.packingFraction * s.L * shape.length * s.W * shape.length * s.H / (std::numbers::pi / 6.0)));
  const double a = s.dMin, b = s.dMax;
  const double meanCube = (b * b * b * b - a * a * a * a) / (4.0 * (b - a > 0.0 ? b - a : 1.0));
  const double meanVolume = std::numbers::pi / 6.0 * (b > a ? meanCube : a * a * a);
  return static_cast<std::size_t>(std::llround(s.packingFraction * s.L * s.W * s.H / meanVolume));
}

// The base lattice: the coarsest nx x ny of spheres of 1.6 d whose gaps stop the smallest flowing sphere.
void baseLattice(Chute& c, double Lx, double Ly, double rMin) {
  c.nx = std::max(1, static_cast<int>(std::floor(Lx / 1.6)));
  c.ny = std::max(1, static_cast<int>(std::floor(Ly / 1.6)));
  for (;;) {
    c.ax = Lx / c.nx;
    c.ay = Ly / c.ny;
    if (0.5 * std::sqrt(c.ax * c.ax + c.ay * c.ay) < 0.8 + rMin) break;
    if (c.ax >= c.ay) ++c.nx; else ++c.ny;
  }
}

// Rods at random positions and uniformly random orientations in a loose column above the
// base, rejected when one of their spheres comes within 0.02 d of a sphere of a rod already
// placed. Testing the spheres, not bounding spheres, lets the column be dense (rod volume
// fraction 0.25, as the spheres'; bounding spheres jam at 0.05 of it for AR 3), so the rain falls from
// a few tens of d, as the spheres' does: from 480 d (H = 40 d) the impacts overran the
// overlap limit of the settling preset.
void rainRods(Chute& c, const ChuteSpec& s, double Lx, double Ly) {
  const RodShape& sh = c.shape;
  const std::size_t n = flowingCount(s, c.shape);
  const double gap = 0.02, R = 0.5 * sh.length + gap;  // bounding sphere and the gap
  const double columnHeight = static_cast<double>(n) * (std::numbers::pi / 6.0) / (0.25 * Lx * Ly) + 2.0 * R;
  std::mt19937_64 rng(s.seed);
  std::uniform_real_distribution<double> ux(0.0, Lx), uy(0.0, Ly), uz(0.2 + R, 0.2 + R + columnHeight);
  std::normal_distribution<double> gauss(0.0, 1.0);
  // Buckets at least a bounding diameter wide: rods that can touch sit in neighbouring ones.
  const int gx = std::max(1, static_cast<int>(Lx / (2.0 * R))), gy = std::max(1, static_cast<int>(Ly / (2.0 * R))),
            gz = std::max(1, static_cast<int>(columnHeight / (2.0 * R)) + 1);
  std::vector<std::vector<std::size_t>> buckets(static_cast<std::size_t>(gx * gy * gz));
  const std::size_t P = sh.centres.size();
  std::vector<std::array<double, 3>> placed, spheres;  // rod centres; their spheres' centres (P per rod)
  std::vector<Quaternion> orientation;
  std::vector<std::array<double, 3>> mine(P);
  std::size_t attempts = 0;
  while (placed.size() < n) {
    if (++attempts > 1000 * n + 100000) throw std::runtime_error("chute: cannot place the rods in the column");
    const double x = ux(rng), y = uy(rng), z = uz(rng);
    // Uniform random rotation: a normalised 4-d Gaussian.
    Quaternion q{gauss(rng), gauss(rng), gauss(rng), gauss(rng)};
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (double& v : q) v /= norm;
    const Vector3 axis = rotateToSpace(q, {1.0, 0.0, 0.0});
    for (std::size_t k = 0; k < P; ++k)
      mine[k] = {x + sh.centres[k] * axis[0], y + sh.centres[k] * axis[1], z + sh.centres[k] * axis[2]};
    const int bx = std::min(gx - 1, static_cast<int>(x / Lx * gx)), by = std::min(gy - 1, static_cast<int>(y / Ly * gy)),
              bz = std::clamp(static_cast<int>((z - 0.2 - R) / columnHeight * gz), 0, gz - 1);
    bool ok = true;
    for (int dz = -1; dz <= 1 && ok; ++dz)
      for (int dy = -1; dy <= 1 && ok; ++dy)
        for (int dx = -1; dx <= 1 && ok; ++dx) {
          const int cx = (bx + dx + gx) % gx, cy = (by + dy + gy) % gy, cz = bz + dz;
          if (cz < 0 || cz >= gz) continue;
          for (std::size_t o : buckets[static_cast<std::size_t>((cz * gy + cy) * gx + cx)]) {
            const double ox = Box::wrap(x - placed[o][0], Lx), oy = Box::wrap(y - placed[o][1], Ly), oz = z - placed[o][2];
            if (ox * ox + oy * oy + oz * oz >= 4.0 * R * R) continue;  // bounding spheres apart
            const double contact = 2.0 * sh.radius + gap;
            for (std::size_t k = 0; k < P && ok; ++k)
              for (std::size_t m = 0; m < P; ++m) {
                const auto& a = mine[k];
                const auto& b2 = spheres[o * P + m];
                const double ex = Box::wrap(a[0] - b2[0], Lx), ey = Box::wrap(a[1] - b2[1], Ly), ez = a[2] - b2[2];
                if (ex * ex + ey * ey + ez * ez < contact * contact) { ok = false; break; }
              }
            if (!ok) break;
          }
        }
    if (!ok) continue;
    buckets[static_cast<std::size_t>((bz * gy + by) * gx + bx)].push_back(placed.size());
    placed.push_back({x, y, z});
    orientation.push_back(q);
    spheres.insert(spheres.end(), mine.begin(), mine.end());
  }
  // Numbered from the bottom up, as the spheres of buildChute (memory order follows space).
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t l, std::size_t r) { return placed[l][2] < placed[r][2]; });
  Bodies bodies;
  for (std::size_t k : order) bodies.add(c.particles, sh, placed[k], orientation[k]);
  bodies.placeSpheres(0, bodies.size(), c.particles, Lx, Ly);
  c.bodies = std::move(bodies);
}

}  // namespace

ChuteSize chuteSize(const ChuteSpec& s) {
  Chute c;
  c.shape = makeRodShape(s.aspectRatio, s.spheresPerRod);
  const bool rods = s.aspectRatio > 1.0;
  const double la = rods ? c.shape.length : 1.0;
  baseLattice(c, s.L * la, s.W * la, rods ? c.shape.radius : 0.5 * s.dMin);
  ChuteSize size;
  size.flowing = flowingCount(s, c.shape);
  size.spheres = size.flowing * (rods ? c.shape.centres.size() : 1);
  size.base = static_cast<std::size_t>(c.nx) * static_cast<std::size_t>(c.ny);
  return size;
}

Chute buildChute(const ChuteSpec& s) {
  if (!(s.L > 2.0 && s.W > 2.0 && s.H > 0.0 && s.dMin > 0.0 && s.dMax >= s.dMin))
    throw std::invalid_argument("chute: needs L, W > 2 d, H > 0 and 0 < dMin <= dMax");
  Chute c;
  const bool rods = s.aspectRatio > 1.0;
  c.shape = makeRodShape(s.aspectRatio, s.spheresPerRod);
  const double la = rods ? c.shape.length : 1.0;
  const double Lx = s.L * la, Ly = s.W * la;
  c.box = Box{Lx, Ly, 0.0};
  baseLattice(c, Lx, Ly, rods ? c.shape.radius : 0.5 * s.dMin);
  for (int j = 0; j < c.ny; ++j)
    for (int i = 0; i < c.nx; ++i) c.particles.add((i + 0.5) * c.ax, (j + 0.5) * c.ay, -0.8, 1.6, true);
  c.baseCount = c.particles.size();
  if (rods) {
    rainRods(c, s, Lx, Ly);
    return c;
  }

  const double a = s.dMin, b = s.dMax;
  const std::size_t n = flowingCount(s, c.shape);
  // A loose column (volume fraction ~0.25) from z = 1.2 d up.
  const double columnHeight = s.packingFraction * s.H / 0.25 + 2.0;
  std::mt19937_64 rng(s.seed);
  std::uniform_real_distribution<double> ux(0.0, s.L), uy(0.0, s.W), uz(1.2, 1.2 + columnHeight), ud(a, b);
  // Rejection on a coarse grid of buckets keeps this O(N).
  const double cell = b + 0.05;
  const int gx = std::max(1, static_cast<int>(s.L / cell)), gy = std::max(1, static_cast<int>(s.W / cell)),
            gz = std::max(1, static_cast<int>(columnHeight / cell) + 1);
  std::vector<std::vector<std::size_t>> buckets(static_cast<std::size_t>(gx * gy * gz));
  auto bucket = [&](double x, double y, double z, int* k) {
    k[0] = std::min(gx - 1, static_cast<int>(x / s.L * gx));
    k[1] = std::min(gy - 1, static_cast<int>(y / s.W * gy));
    k[2] = std::clamp(static_cast<int>((z - 1.2) / columnHeight * gz), 0, gz - 1);
  };
  struct Placed {
    double x, y, z, d;
  };
  std::vector<Placed> column;
  column.reserve(n);
  std::size_t placed = 0, attempts = 0;
  while (placed < n) {
    if (++attempts > 1000 * n + 100000) throw std::runtime_error("chute: cannot place the particles in the column");
    const double x = ux(rng), y = uy(rng), z = uz(rng), d = ud(rng);
    int k[3];
    bucket(x, y, z, k);
    bool ok = true;
    for (int dz = -1; dz <= 1 && ok; ++dz)
      for (int dy = -1; dy <= 1 && ok; ++dy)
        for (int dx = -1; dx <= 1 && ok; ++dx) {
          const int bx = (k[0] + dx + gx) % gx, by = (k[1] + dy + gy) % gy, bz = k[2] + dz;
          if (bz < 0 || bz >= gz) continue;
          for (std::size_t q : buckets[static_cast<std::size_t>((bz * gy + by) * gx + bx)]) {
            const Placed& P = column[q];
            const double ddx = Box::wrap(x - P.x, s.L), ddy = Box::wrap(y - P.y, s.W), ddz = z - P.z;
            const double rr = 0.5 * (d + P.d) + 0.02;
            if (ddx * ddx + ddy * ddy + ddz * ddz < rr * rr) { ok = false; break; }
          }
        }
    if (!ok) continue;
    buckets[static_cast<std::size_t>((k[2] * gy + k[1]) * gx + k[0])].push_back(column.size());
    column.push_back({x, y, z, d});
    ++placed;
  }
  // Numbered from the bottom of the column up: the column settles without much vertical
  // mixing, so particles close in space stay close in memory (docs/physics.md §2: cell-sorted particles).
  // At H = 20 d the arrays fit in L2 and the order made no measurable difference; it is meant
  // for beds whose arrays do not (H = 40 d rods: 19 250 spheres).
  std::stable_sort(column.begin(), column.end(), [](const Placed& l, const Placed& r) { return l.z < r.z; });
  for (const Placed& q : column) c.particles.add(q.x, q.y, q.z, q.d, false);
  return c;
}

double layerThickness(const Chute& c, const Particles& p) {
  double sum = 0.0;
  for (std::size_t i = c.baseCount; i < p.size(); ++i) sum += p.z[i];
  return c.flowing() ? 2.0 * sum / static_cast<double>(c.flowing()) : 0.0;
}

double meanVelocity(const Chute& c, const Particles& p) {
  double sum = 0.0;
  for (std::size_t i = c.baseCount; i < p.size(); ++i) sum += p.vx[i];
  return c.flowing() ? sum / static_cast<double>(c.flowing()) : 0.0;
}

double layerThickness(const Chute& c, const DemEngine& e) {
  const Bodies* b = e.bodies();
  if (!b) return layerThickness(c, e.particles());
  double sum = 0.0;
  for (double z : b->z) sum += z;
  return b->size() ? 2.0 * sum / static_cast<double>(b->size()) : 0.0;
}

double meanVelocity(const Chute& c, const DemEngine& e) {
  const Bodies* b = e.bodies();
  if (!b) return meanVelocity(c, e.particles());
  double sum = 0.0;
  for (double v : b->vx) sum += v;
  return b->size() ? sum / static_cast<double>(b->size()) : 0.0;
}

std::unique_ptr<DemEngine> startEngine(const Particles& p, const std::optional<Bodies>& bodies, const DemSettings& s) {
  if (bodies) return std::make_unique<DemEngine>(p, *bodies, s);
  return std::make_unique<DemEngine>(p, s);
}

std::array<double, 3> tiltedGravity(double thetaDeg) {
  const double t = thetaDeg * std::numbers::pi / 180.0;
  return {std::sin(t), 0.0, -std::cos(t)};
}

}  // namespace granflow::dem
