#include "granflow/app/OutputLayout.hpp"

#include <sstream>

namespace granflow::app {
namespace {

std::vector<std::string> segments(const std::string& path) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : path) {
    if (c == '/') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

bool matches(const std::string& pattern, const std::string& path) {
  const auto p = segments(pattern), s = segments(path);
  if (p.size() != s.size()) return false;
  for (std::size_t k = 0; k < p.size(); ++k)
    if (p[k] != "*" && p[k] != s[k]) return false;
  return true;
}

// The 1-D compare metrics (CompareMetrics::names) and the 2-D ones (CompareMetrics2D::names).
const std::vector<DatasetDoc> kMetrics1D{
    {"runout_m", "m", "horizontal travel of the front from its initial position", ""},
    {"deposit_length_m", "m", "deposit length along the bed, front to rear (run.edge_volume_fraction beyond each)", ""},
    {"max_thickness_m", "m", "largest deposit thickness, normal to the bed", ""},
    {"com_travel_m", "m", "horizontal travel of the centre of mass", ""},
    {"angle_of_reach_deg", "deg", "angle of reach: from the release's rear to the deposit front", ""},
    {"stop_time_s", "s", "time the run stopped (at rest, or t_end_s)", ""}};
const std::vector<DatasetDoc> kMetrics2D{
    {"reach_length_m", "m", "farthest point reached along the path (or fall line), from the top of the release", ""},
    {"angle_of_reach_deg", "deg", "angle of reach from the top of the release to the farthest point reached", ""},
    {"travel_angle_deg", "deg", "travel angle of the centre of mass", ""},
    {"deposit_area_m2", "m^2", "horizontal area of the deposit (cells deeper than the arrival depth)", ""},
    {"max_thickness_m", "m", "largest deposit thickness, normal to the bed", ""},
    {"stop_time_s", "s", "time the run stopped (at rest, or t_end_s)", ""},
    {"outflow_fraction", "1", "fraction of the released volume that left the domain", ""}};

void addMetrics(FileLayout& l, const std::vector<DatasetDoc>& metrics) {
  for (const auto& m : metrics) {
    l.datasets.push_back({"/nominal/" + m.path, m.units, "[AR] nominal run: " + m.description, ""});
    l.datasets.push_back({"/samples/" + m.path, m.units, "[AR, sample] Monte Carlo runs: " + m.description, ""});
  }
}

}  // namespace

const DatasetDoc* FileLayout::find(const std::string& path) const {
  for (const auto& d : datasets)
    if (matches(d.path, path)) return &d;
  return nullptr;
}

const FileLayout& runoutLayout1D() {
  static const FileLayout l{
      "runout-1d",
      "runout.h5",
      "granflow runout (1-D scene: [topography] slope_to_plane or profile)",
      {{"/mesh/s", "m", "[cell] cell centres: arc length along the bed", ""},
       {"/mesh/x", "m", "[cell] horizontal position of the cell centres", ""},
       {"/mesh/z", "m", "[cell] bed elevation at the cell centres", ""},
       {"/mesh/theta_deg", "deg", "[cell] bed slope angle", ""},
       {"/snapshots/t", "s", "[time] snapshot times (run.output_interval_s apart, and the end)", ""},
       {"/snapshots/h", "m", "[time, cell] thickness normal to the bed", ""},
       {"/snapshots/u", "m/s", "[time, cell] depth-averaged velocity along the bed", ""},
       {"/time_series/t", "s", "[sample] sample times (output_interval_s / 20 apart, and the end)", ""},
       {"/time_series/front", "m", "[sample] front along s (run.edge_volume_fraction of the volume beyond it)", ""},
       {"/time_series/rear", "m", "[sample] rear along s (the same fraction behind it)", ""},
       {"/time_series/volume", "m^2", "[sample] volume per unit width on the mesh", ""},
       {"/time_series/outflow", "m^2", "[sample] volume per unit width that left the mesh", ""},
       {"/time_series/kinetic_energy", "m^4/s^2", "[sample] kinetic energy per unit density and width", ""},
       {"/time_series/max_speed", "m/s", "[sample] largest speed of a cell", ""},
       {"/peak/depth", "m", "[cell] largest thickness over the run", ""},
       {"/peak/speed", "m/s", "[cell] largest speed over the run", ""},
       {"/envelopes/max_depth", "m", "[cell] deprecated: the same as /peak/depth (removed in the next release)", ""},
       {"/envelopes/max_speed", "m/s", "[cell] deprecated: the same as /peak/speed (removed in the next release)", ""},
       {"/deposit/h", "m", "[cell] final thickness normal to the bed", ""},
       {"/stations/s", "m", "[station] positions along s (run.stations_m)", ""},
       {"/stations/arrival_time", "s", "[station] first time h exceeded the arrival depth (NaN: never)", ""}}};
  return l;
}

const FileLayout& runoutLayout2D() {
  static const FileLayout l{
      "runout-2d",
      "runout.h5",
      "granflow runout (2-D scene: an analytic surface or [topography] kind = raster)",
      {{"/mesh/x", "m", "[x] cell-centre x (columns; on a DEM its CRS's easting)", ""},
       {"/mesh/y", "m", "[y] cell-centre y (rows, south first; on a DEM its CRS's northing)", ""},
       {"/mesh/z", "m", "[y, x] bed elevation at the cell centres", ""},
       {"/mesh/cos_theta", "1", "[y, x] cosine of the bed slope, (1 + |grad b|^2)^-1/2", ""},
       {"/mesh/inside", "flag", "[y, x] 1 in the domain, 0 on cells without data (an outflow boundary)", ""},
       {"/snapshots/t", "s", "[time] snapshot times (distinct, increasing)", ""},
       {"/snapshots/h", "m", "[time, y, x] thickness normal to the bed", ""},
       {"/snapshots/u", "m/s", "[time, y, x] horizontal projection of the velocity, x component", ""},
       {"/snapshots/v", "m/s", "[time, y, x] horizontal projection of the velocity, y component", ""},
       {"/peak/depth", "m", "[y, x] largest thickness over the run", ""},
       {"/peak/speed", "m/s", "[y, x] largest speed along the bed while h exceeds the arrival depth", ""},
       {"/peak/pressure", "kPa", "[y, x] largest rho u^2 while h exceeds maps.depth_threshold_m (rho = maps.density_kg_m3)",
        "on a DEM"},
       {"/peak/arrival_time", "s", "[y, x] first time h exceeds maps.depth_threshold_m (NaN: never)", "on a DEM"},
       {"/initial/h", "m", "[y, x] released thickness normal to the bed", ""},
       {"/deposit/h", "m", "[y, x] final thickness normal to the bed", ""},
       {"/time_series/t", "s", "[sample] sample times (output_interval_s / 20 apart, and the end)", ""},
       {"/time_series/front", "m", "[sample] largest xi (or path position) of a cell deeper than the arrival depth", ""},
       {"/time_series/volume", "m^3", "[sample] volume in the domain (sum of h / cos theta dA)", ""},
       {"/time_series/outflow", "m^3", "[sample] volume that left the domain", ""},
       {"/time_series/kinetic_energy", "m^5/s^2", "[sample] kinetic energy per unit density", ""},
       {"/time_series/max_speed", "m/s", "[sample] largest speed along the bed", ""},
       {"/time_series/wet_area", "m^2", "[sample] horizontal area of cells deeper than the arrival depth", ""},
       {"/time_series/active_tiles", "1", "[sample] tiles the solver worked on", ""},
       {"/terrain/release_x", "m", "[vertex] release outline vertices, x", "on a DEM with a polygon release"},
       {"/terrain/release_y", "m", "[vertex] release outline vertices, y", "on a DEM with a polygon release"},
       {"/terrain/release_ring_start", "1", "[ring] index of each ring's first vertex", "on a DEM with a polygon release"},
       {"/terrain/path_x", "m", "[vertex] path (maps.path_file or steepest descent) vertices, x", "on a DEM"},
       {"/terrain/path_y", "m", "[vertex] path vertices, y", "on a DEM"},
       {"/terrain/along", "m", "[y, x] each cell's position along the path (arc length of its nearest point)", "on a DEM"}}};
  return l;
}

const FileLayout& compareLayout1D() {
  static const FileLayout l = [] {
    FileLayout f{"compare-1d", "compare.h5", "granflow compare (1-D scene)", {}};
    f.datasets = {{"/AR", "1", "[AR] aspect ratios compared", ""},
                  {"/beta", "1", "[AR] beta of the nominal calibration", ""},
                  {"/nominal/runout_m_beta_fixed", "m", "[AR] nominal run with beta held at the first AR's value", ""},
                  {"/runs_not_at_rest", "1", "[AR] runs (nominal and samples) that hit t_end_s still moving", ""},
                  {"/runs_lost_mass", "1", "[AR] runs (nominal and samples) whose mass partly left the mesh", ""},
                  {"/mesh/x", "m", "[cell] horizontal position of the cell centres", ""},
                  {"/samples/not_at_rest", "flag", "[AR, sample] 1: the sample hit t_end_s still moving", ""},
                  {"/samples/lost_mass", "flag", "[AR, sample] 1: mass left the mesh (its runout is a lower bound)", ""},
                  {"/runs/*/deposit_h", "m", "[cell] nominal run's deposit thickness (group AR_<ar>); attribute stop_reason", ""},
                  {"/runs/*/time", "s", "[sample] nominal run's sample times", ""},
                  {"/runs/*/front_s", "m", "[sample] nominal run's front along s", ""}};
    addMetrics(f, kMetrics1D);
    return f;
  }();
  return l;
}

const FileLayout& compareLayout2D() {
  static const FileLayout l = [] {
    FileLayout f{"compare-2d", "compare.h5", "granflow compare (2-D scene)", {}};
    f.datasets = {{"/AR", "1", "[AR] aspect ratios compared", ""},
                  {"/beta", "1", "[AR] beta of the nominal calibration", ""},
                  {"/nominal/reach_length_m_beta_fixed", "m", "[AR] nominal run with beta held at the first AR's value", ""},
                  {"/runs_not_at_rest", "1", "[AR] runs (nominal and samples) that hit t_end_s still moving", ""},
                  {"/runs_lost_mass", "1", "[AR] runs (nominal and samples) whose mass partly left the domain", ""},
                  {"/initial/h", "m", "[y, x] released thickness normal to the bed (nominal volume)", ""},
                  {"/runs/*/peak_depth", "m", "[y, x] nominal run's peak thickness (group AR_<ar>)", ""},
                  {"/runs/*/exceedance", "1", "[y, x] fraction of the runs whose peak thickness exceeded threshold_m", ""}};
    for (const auto& d : runoutLayout2D().datasets)
      if (d.path.rfind("/mesh/", 0) == 0) f.datasets.push_back(d);
    addMetrics(f, kMetrics2D);
    return f;
  }();
  return l;
}

std::vector<const FileLayout*> outputLayouts() {
  return {&runoutLayout1D(), &runoutLayout2D(), &compareLayout1D(), &compareLayout2D()};
}

std::string outputLayoutsMarkdown() {
  std::ostringstream m;
  m << "# HDF5 output layouts\n\n"
    << "Generated by `granflow layouts` from `apps/lib/src/OutputLayout.cpp`, the table the writer itself\n"
    << "uses: every dataset below carries the attributes `units` and `description` shown here, and the\n"
    << "file's root attribute `layout` names its section. A test runs each command and checks its files\n"
    << "against this page both ways.\n\n"
    << "Conventions: shapes in brackets, slowest index first ([time, y, x]; rows south first); `1` is\n"
    << "dimensionless, `flag` is 0 or 1. Attributes cannot carry attributes: an attribute's unit is\n"
    << "the suffix of its name (`_m`, `_s`, `_deg`, `_m_s`, `_m2`, `_m3`, `_kg_m3`); a name without a suffix\n"
    << "is dimensionless or text. Every file's root carries `command`, `scene`, `code_version`,\n"
    << "`threads`, `wall_time_s`, `created` and `layout`.\n";
  for (const FileLayout* l : outputLayouts()) {
    m << "\n## `" << l->file << "` (" << l->id << ")\n\n" << "Written by " << l->commands << ".\n\n"
      << "| dataset | units | description | written |\n|---|---|---|---|\n";
    for (const auto& d : l->datasets)
      m << "| `" << d.path << "` | " << d.units << " | " << d.description << " | " << (d.when.empty() ? "always" : d.when)
        << " |\n";
  }
  return m.str();
}

}  // namespace granflow::app
