// The LAMMPS deck of `granflow bench dem --lammps` describes the engine's state and model: every
// atom with its diameter, mass (through density), wrapped position and velocity; the contact
// constants, time step and gravity of the settings; rods as molecules with intra-rod pairs
// excluded. LAMMPS itself is not needed (its loop-time line is parsed from a sample log).
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <numbers>
#include <sstream>

#include "TestSupport.hpp"
#include "granflow/app/LammpsDeck.hpp"
#include "granflow/dem/Chute.hpp"
#include "granflow/dem/DemEngine.hpp"

using namespace granflow;

namespace {

/// Lines of the section `name` of a LAMMPS data file, split into numbers.
std::vector<std::vector<double>> section(const std::string& data, const std::string& name) {
  std::istringstream in(data);
  std::string line;
  while (std::getline(in, line) && line.rfind(name, 0) != 0) {
  }
  std::vector<std::vector<double>> rows;
  std::getline(in, line);  // the blank line after the header
  while (std::getline(in, line) && !line.empty()) {
    std::istringstream fields(line);
    std::vector<double> row;
    for (double v; fields >> v;) row.push_back(v);
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

TEST_CASE("The LAMMPS deck of a sphere chute carries every atom's state and the contact model", "[app][lammps]") {
  dem::ChuteSpec spec;
  spec.L = 6.0;
  spec.W = 4.0;
  spec.H = 3.0;
  const dem::Chute c = dem::buildChute(spec);
  const dem::DemSettings ds = test::softChuteSettings(c, 25.0);
  auto engine = dem::startEngine(c.particles, c.bodies, ds);
  engine->run(2000);  // particles have moved, some across the periodic edges
  const dem::Particles& p = engine->particles();
  const app::LammpsDeck deck = app::lammpsChuteDeck(*engine, 500, 0.1, false);

  const auto atoms = section(deck.data, "Atoms # sphere");
  const auto velocities = section(deck.data, "Velocities");
  REQUIRE(atoms.size() == p.size());
  REQUIRE(velocities.size() == p.size());
  std::size_t fixed = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& a = atoms[i];
    REQUIRE(a.size() == 10);  // id type diameter density x y z ix iy iz
    CHECK(a[7] == 0.0);  // free spheres need no image flags
    CHECK(a[8] == 0.0);
    CHECK(a[0] == Approx(static_cast<double>(i + 1)));
    CHECK(a[1] == Approx(p.fixed(i) ? 2.0 : 1.0));
    CHECK(a[2] == Approx(2.0 * p.radius[i]).epsilon(1e-15));
    // mass = density * pi/6 * d^3 reproduces the engine's mass
    CHECK(a[3] * std::numbers::pi / 6.0 * a[2] * a[2] * a[2] == Approx(p.mass[i]).epsilon(1e-14));
    CHECK(a[4] >= 0.0);
    CHECK(a[4] < ds.box.Lx);
    CHECK(a[5] >= 0.0);
    CHECK(a[5] < ds.box.Ly);
    CHECK(dem::Box::wrap(a[4] - p.x[i], ds.box.Lx) == Approx(0.0).margin(1e-12));
    CHECK(a[6] == Approx(p.z[i]).epsilon(1e-15));
    CHECK(velocities[i][1] == Approx(p.vx[i]).epsilon(1e-15).margin(1e-300));
    CHECK(velocities[i][5] == Approx(p.wy[i]).epsilon(1e-15).margin(1e-300));
    fixed += p.fixed(i) ? 1 : 0;
  }
  CHECK(fixed == c.baseCount);
  CHECK(deck.data.find("Molecules") == std::string::npos);

  // m_eff gamma_n of LAMMPS equals the restitution law's c_n for two unit spheres.
  const std::string key = "pair_style gran/hooke/history ";
  const auto at = deck.input.find(key);
  REQUIRE(at != std::string::npos);
  std::istringstream pair(deck.input.substr(at + key.size()));
  double kn = 0, kt = 0, gammaN = 0, gammaT = -1, mu = 0;
  pair >> kn >> kt >> gammaN >> gammaT >> mu;
  CHECK(kn == ds.contact.kn);
  CHECK(kt == ds.contact.kt);
  CHECK(0.5 * gammaN == Approx(ds.contact.normalDamping(0.5)).epsilon(1e-14));
  CHECK(gammaT == 0.0);
  CHECK(mu == ds.contact.mu);
  CHECK(deck.input.find("fix move flow nve/sphere") != std::string::npos);
  CHECK(deck.input.find("run 500") != std::string::npos);
  CHECK(deck.input.find("newton off") != std::string::npos);
  std::ostringstream gravity;
  gravity.precision(17);
  gravity << "gravity 1.0 vector " << ds.gravity[0] << " " << ds.gravity[1] << " " << ds.gravity[2];
  CHECK(deck.input.find(gravity.str()) != std::string::npos);
}

TEST_CASE("The LAMMPS deck of a rod chute makes each rod a rigid/small molecule", "[app][lammps][clump]") {
  dem::ChuteSpec spec;
  spec.aspectRatio = 3.0;
  spec.L = 4.0;  // rod lengths
  spec.W = 3.0;
  spec.H = 2.0;
  const dem::Chute c = dem::buildChute(spec);
  auto engine = dem::startEngine(c.particles, c.bodies, test::softChuteSettings(c, 25.0));
  engine->run(200);
  const dem::Particles& p = engine->particles();
  const app::LammpsDeck deck = app::lammpsChuteDeck(*engine, 100, 0.1, true);
  const auto molecules = section(deck.data, "Molecules");
  const auto atoms = section(deck.data, "Atoms # sphere");
  REQUIRE(molecules.size() == p.size());
  REQUIRE(atoms.size() == p.size());
  // Unwrapped with the image flags (as LAMMPS reads them) every rod is whole: its spheres lie
  // within one rod length of the first, also for rods across the periodic edges.
  const dem::Box& box = engine->box();
  bool crossesEdge = false;
  for (std::size_t b = 0; b < engine->bodies()->size(); ++b) {
    const std::size_t first = engine->bodies()->first[b];
    for (std::size_t k = 0; k < engine->bodies()->count[b]; ++k) {
      const auto& a = atoms[first + k];
      const auto& f = atoms[first];
      const double dx = a[4] + a[7] * box.Lx - (f[4] + f[7] * box.Lx), dy = a[5] + a[8] * box.Ly - (f[5] + f[8] * box.Ly),
                   dz = a[6] - f[6];
      CHECK(std::sqrt(dx * dx + dy * dy + dz * dz) < 2.1);  // AR 3: sphere centres span 2 d
      crossesEdge = crossesEdge || a[7] != f[7] || a[8] != f[8];
    }
  }
  CHECK(crossesEdge);  // the check above has met the case it is for
  std::map<int, int> perMolecule;
  for (std::size_t i = 0; i < p.size(); ++i) {
    CHECK(molecules[i][1] == Approx(p.body[i] + 1.0));  // the base is molecule 0
    if (p.body[i] >= 0) ++perMolecule[p.body[i]];
  }
  REQUIRE(perMolecule.size() == engine->bodies()->size());
  for (const auto& [body, count] : perMolecule) CHECK(count == static_cast<int>(engine->bodies()->count[static_cast<std::size_t>(body)]));
  CHECK(deck.input.find("fix move flow rigid/small molecule") != std::string::npos);
  CHECK(deck.input.find("exclude molecule/intra flow") != std::string::npos);
  CHECK(deck.input.find("read_data chute.data fix rodmol NULL Molecules") != std::string::npos);
  // ghosts reach one rod length (3 d at AR 3, plus a diameter and the skin) across the edges
  const auto at = deck.input.find("comm_modify vel yes cutoff ");
  REQUIRE(at != std::string::npos);
  const double cutoff = std::stod(deck.input.substr(at + 27));
  CHECK(cutoff > 3.0);
  CHECK(cutoff < 6.0);
}

TEST_CASE("The loop time is read from a LAMMPS log", "[app][lammps]") {
  const std::string log =
      "Setting up Verlet run ...\n"
      "Step KinEng\n       0    1.2\n    4000    1.3\n"
      "Loop time of 12.5 on 1 procs for 4000 steps with 2350 atoms\n\n"
      "Performance: 1724.138 tau/day, 319.488 timesteps/s\n";
  REQUIRE(app::lammpsLoopSeconds(log).has_value());
  CHECK(*app::lammpsLoopSeconds(log) == 12.5);
  CHECK_FALSE(app::lammpsLoopSeconds("ERROR: Lost atoms\n").has_value());
}
