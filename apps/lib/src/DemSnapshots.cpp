#include "granflow/app/DemSnapshots.hpp"

#include <sstream>

#include "granflow/app/Hdf5File.hpp"
#include "granflow/dem/RigidRotation.hpp"

namespace granflow::app {

std::vector<double> rodAxes(const std::vector<double>& quaternions) {
  std::vector<double> axes;
  axes.reserve(quaternions.size() / 4 * 3);
  for (std::size_t k = 0; k + 3 < quaternions.size(); k += 4) {
    const dem::Vector3 a = dem::rotateToSpace({quaternions[k], quaternions[k + 1], quaternions[k + 2], quaternions[k + 3]}, {1.0, 0.0, 0.0});
    axes.insert(axes.end(), a.begin(), a.end());
  }
  return axes;
}

void writeSnapshots(Hdf5Writer& h5, const std::vector<DemSnapshot>& snaps, const dem::Particles& p, std::size_t baseCount,
                    const dem::Box& box) {
  const std::size_t s = snaps.size(), n = p.size();
  std::vector<double> time, step;
  for (const auto& sn : snaps) {
    time.push_back(sn.time);
    step.push_back(static_cast<double>(sn.step));
  }
  const std::pair<const char*, std::vector<double> DemSnapshot::*> fields[] = {
      {"position", &DemSnapshot::position}, {"velocity", &DemSnapshot::velocity}, {"omega", &DemSnapshot::omega}};
  for (const auto& [name, field] : fields) {
    const std::string g = std::string("/particles/all/") + name;
    h5.dataset(g + "/value", stacked(snaps, field), {s, n, 3});
    h5.dataset(g + "/time", time);
    h5.dataset(g + "/step", step);
  }
  if (s > 0 && !snaps.front().orientation.empty()) {
    const std::vector<double> q = stacked(snaps, &DemSnapshot::orientation);
    h5.dataset("/particles/all/orientation/value", q, {s, n, 4});
    h5.dataset("/particles/all/orientation/time", time);
    h5.dataset("/particles/all/orientation/step", step);
    h5.dataset("/particles/all/axis/value", rodAxes(q), {s, n, 3});
    h5.dataset("/particles/all/axis/time", time);
    h5.dataset("/particles/all/axis/step", step);
  }
  std::vector<double> body(n), fixed(n);
  for (std::size_t i = 0; i < n; ++i) {
    body[i] = p.body.empty() ? static_cast<double>(i) : static_cast<double>(p.body[i]);  // -1: the base
    fixed[i] = i < baseCount ? 1.0 : 0.0;
  }
  h5.dataset("/particles/all/radius", p.radius);
  h5.dataset("/particles/all/body", body);
  h5.dataset("/particles/all/fixed", fixed);
  h5.dataset("/particles/all/box/edges", {box.Lx, box.Ly, box.Lz});
  h5.attribute("/particles/all/position", "unit", std::string("d"));
  h5.attribute("/particles/all/velocity", "unit", std::string("sqrt(g d)"));
  h5.attribute("/particles/all/omega", "unit", std::string("1/tau"));
}

std::string snapshotsXdmf(const std::string& h5Name, std::size_t count, std::size_t n, const std::vector<DemSnapshot>& snaps) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
    << "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  auto slab = [&](const char* field, std::size_t k, int components = 3) {
    std::ostringstream d;
    d << "      <DataItem ItemType=\"HyperSlab\" Dimensions=\"1 " << n << " " << components << "\" Type=\"HyperSlab\">\n"
      << "       <DataItem Dimensions=\"3 3\" Format=\"XML\">" << k << " 0 0 1 1 1 1 " << n << " " << components << "</DataItem>\n"
      << "       <DataItem Dimensions=\"" << count << " " << n << " " << components
      << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5Name << ":/particles/all/" << field << "/value</DataItem>\n"
      << "      </DataItem>\n";
    return d.str();
  };
  // Rods: the body axis as a vector (ParaView's Glyph orients a cylinder by it) and the
  // quaternion (w, x, y, z) as a 4-component array.
  auto rodFields = [&](std::size_t k) {
    if (snaps[k].orientation.empty()) return std::string();
    std::ostringstream d;
    d << "    <Attribute Name=\"axis\" AttributeType=\"Vector\" Center=\"Node\">\n" << slab("axis", k) << "    </Attribute>\n"
      << "    <Attribute Name=\"orientation\" AttributeType=\"Matrix\" Center=\"Node\">\n" << slab("orientation", k, 4)
      << "    </Attribute>\n";
    return d.str();
  };
  auto scalar = [&](const char* name) {
    std::ostringstream d;
    d << "    <Attribute Name=\"" << name << "\" AttributeType=\"Scalar\" Center=\"Node\">\n"
      << "     <DataItem Dimensions=\"" << n << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5Name << ":/particles/all/"
      << name << "</DataItem>\n    </Attribute>\n";
    return d.str();
  };
  for (std::size_t k = 0; k < snaps.size(); ++k) {
    x << "   <Grid Name=\"step_" << snaps[k].step << "\" GridType=\"Uniform\">\n"
      << "    <Time Value=\"" << snaps[k].time << "\"/>\n"
      << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\"/>\n"
      << "    <Geometry GeometryType=\"XYZ\">\n" << slab("position", k) << "    </Geometry>\n"
      << "    <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n" << slab("velocity", k) << "    </Attribute>\n"
      << "    <Attribute Name=\"omega\" AttributeType=\"Vector\" Center=\"Node\">\n" << slab("omega", k) << "    </Attribute>\n"
      << rodFields(k) << scalar("radius") << scalar("body") << scalar("fixed") << "   </Grid>\n";
  }
  x << "  </Grid>\n </Domain>\n</Xdmf>\n";
  return x.str();
}

}  // namespace granflow::app
