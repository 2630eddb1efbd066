#include "granflow/app/LammpsDeck.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>

namespace granflow::app {

LammpsDeck lammpsChuteDeck(const dem::DemEngine& engine, long steps, double skin, bool newton) {
  const dem::Particles& p = engine.particles();
  const dem::DemSettings& s = engine.settings();
  const dem::Bodies* bodies = engine.bodies();
  const std::size_t n = p.size();
  double zmin = 0.0, zmax = 0.0, dmax = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    zmin = std::min(zmin, p.z[i] - p.radius[i]);
    zmax = std::max(zmax, p.z[i] + p.radius[i]);
    dmax = std::max(dmax, 2.0 * p.radius[i]);
  }
  std::ostringstream data;
  data << std::setprecision(17);
  data << "LAMMPS data file: a granflow DEM state (granflow bench dem --lammps)\n\n"
       << n << " atoms\n2 atom types\n\n"
       << 0.0 << " " << s.box.Lx << " xlo xhi\n"
       << 0.0 << " " << s.box.Ly << " ylo yhi\n"
       << zmin - 1.0 << " " << zmax + 10.0 << " zlo zhi\n\n"
       << "Atoms # sphere\n\n";
  const double unitVolume = std::numbers::pi / 6.0;  // a sphere of diameter 1 has mass 1
  // Image flags keep each rod whole: LAMMPS unwraps x + ix L, so a rod's spheres are written
  // at their body's centre plus their minimum-image offset, folded into the box with the flag.
  auto folded = [](double x, double L, long& image) {
    image = L > 0.0 ? static_cast<long>(std::floor(x / L)) : 0;
    return x - static_cast<double>(image) * L;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const double d = 2.0 * p.radius[i];
    double ux = p.x[i], uy = p.y[i];  // free spheres: the engine keeps them inside the box
    if (bodies && p.body[i] >= 0) {
      const auto b = static_cast<std::size_t>(p.body[i]);
      ux = bodies->x[b] + dem::Box::wrap(p.x[i] - bodies->x[b], s.box.Lx);
      uy = bodies->y[b] + dem::Box::wrap(p.y[i] - bodies->y[b], s.box.Ly);
    }
    long ix = 0, iy = 0;
    const double fx = folded(ux, s.box.Lx, ix), fy = folded(uy, s.box.Ly, iy);
    data << i + 1 << " " << (p.fixed(i) ? 2 : 1) << " " << d << " " << p.mass[i] / (unitVolume * d * d * d) << " " << fx << " "
         << fy << " " << p.z[i] << " " << ix << " " << iy << " 0\n";
  }
  data << "\nVelocities\n\n";
  for (std::size_t i = 0; i < n; ++i)
    data << i + 1 << " " << p.vx[i] << " " << p.vy[i] << " " << p.vz[i] << " " << p.wx[i] << " " << p.wy[i] << " " << p.wz[i] << "\n";
  if (bodies) {
    data << "\nMolecules\n\n";
    for (std::size_t i = 0; i < n; ++i) data << i + 1 << " " << (p.body[i] >= 0 ? p.body[i] + 1 : 0) << "\n";
  }

  const dem::ContactLaw& c = s.contact;
  // gamma_n such that m_eff gamma_n is this law's c_n for two unit spheres (m_eff = 1/2).
  const double gammaN = c.damping == dem::DampingForm::FixedGamma ? c.gammaN : c.normalDamping(0.5) / 0.5;
  std::ostringstream in;
  in << std::setprecision(17);
  in << "# A granflow DEM state run by LAMMPS with the same model (granflow bench dem --lammps)\n"
     << "units lj\natom_style sphere\n" << (bodies ? "atom_modify map array\n" : "")  // rigid/small needs the atom map
     << "dimension 3\nboundary p p m\nnewton " << (newton ? "on" : "off") << "\n"
     << "comm_modify vel yes";
  if (bodies) {
    double rodLength = 0.0;
    for (std::size_t b = 0; b < bodies->size(); ++b) {
      const auto first = static_cast<std::size_t>(bodies->first[b]), count = static_cast<std::size_t>(bodies->count[b]);
      const std::size_t last = first + count - 1;
      double dx = dem::Box::wrap(p.x[last] - p.x[first], s.box.Lx), dy = dem::Box::wrap(p.y[last] - p.y[first], s.box.Ly),
             dz = p.z[last] - p.z[first];
      rodLength = std::max(rodLength, std::sqrt(dx * dx + dy * dy + dz * dz) + 2.0 * p.radius[first]);
    }
    in << " cutoff " << rodLength + dmax + skin << "\n"  // ghosts must carry whole rods across the periodic edges
       << "fix rodmol all property/atom mol ghost yes\n"
       << "read_data chute.data fix rodmol NULL Molecules\n";
  } else {
    in << "\nread_data chute.data\n";
  }
  in << "group flow type 1\ngroup base type 2\n"
     << "pair_style gran/hooke/history " << c.kn << " " << c.kt << " " << gammaN << " 0.0 " << c.mu << " 1\n"
     << "pair_coeff * *\n"
     << "neighbor " << skin << " bin\n"
     << "neigh_modify delay 0 every 1 check yes exclude type 2 2" << (bodies ? " exclude molecule/intra flow" : "") << "\n"
     << "timestep " << s.dt << "\n"
     << "fix frozen base freeze\n";
  if (bodies)
    in << "fix move flow rigid/small molecule\n"
       << "compute rtemp flow temp/sphere\ncompute_modify rtemp dynamic/dof yes\nthermo_modify temp rtemp\n";
  else
    in << "fix move flow nve/sphere\n";
  in << "fix gravity flow gravity 1.0 vector " << s.gravity[0] << " " << s.gravity[1] << " " << s.gravity[2] << "\n"
     << "thermo " << steps << "\n"
     << "run " << steps << "\n";
  return {data.str(), in.str()};
}

std::optional<double> lammpsLoopSeconds(const std::string& log) {
  std::optional<double> seconds;
  std::istringstream lines(log);
  for (std::string line; std::getline(lines, line);) {
    const std::string key = "Loop time of ";
    if (line.rfind(key, 0) != 0) continue;
    try {
      seconds = std::stod(line.substr(key.size()));
    } catch (const std::exception&) {
    }
  }
  return seconds;
}

}  // namespace granflow::app
