#include "granflow/app/OutputLayout.hpp"

#include <algorithm>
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

bool pathMatches(const std::string& pattern, const std::string& path) {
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

// compare.h5's per-AR summary, as compare.csv's columns of the same names (1-D and 2-D alike
// but for the fixed-beta metric and what mass leaves).
std::vector<DatasetDoc> perArDocs(const std::string& fixedBetaMetric, const std::string& domain) {
  return {{"/AR", "1", "[AR] aspect ratios compared", ""},
          {"/beta", "1", "[AR] beta of the nominal calibration", ""},
          {"/nominal/" + fixedBetaMetric + "_beta_fixed", "m", "[AR] nominal run with beta held at the first AR's value", ""},
          {"/runs_not_at_rest", "1", "[AR] runs (nominal and samples) that hit t_end_s still moving", ""},
          {"/runs_lost_mass", "1", "[AR] runs (nominal and samples) whose mass partly left the " + domain, ""}};
}

void addMetrics(FileLayout& l, const std::vector<DatasetDoc>& metrics) {
  for (const auto& m : metrics) {
    l.datasets.push_back({"/nominal/" + m.path, m.units, "[AR] nominal run: " + m.description, ""});
    l.datasets.push_back({"/samples/" + m.path, m.units, "[AR, sample] Monte Carlo runs: " + m.description, ""});
  }
}

}  // namespace

bool DatasetDoc::matches(const std::string& p) const { return pathMatches(path, p); }

const DatasetDoc* FileLayout::find(const std::string& path) const {
  for (const auto& d : datasets)
    if (d.matches(path)) return &d;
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
    FileLayout f{"compare-1d", "compare.h5", "granflow compare (1-D scene)", perArDocs("runout_m", "mesh")};
    f.datasets.insert(f.datasets.end(), {
                  {"/mesh/x", "m", "[cell] horizontal position of the cell centres", ""},
                  {"/samples/not_at_rest", "flag", "[AR, sample] 1: the sample hit t_end_s still moving", ""},
                  {"/samples/lost_mass", "flag", "[AR, sample] 1: mass left the mesh (its runout is a lower bound)", ""},
                  {"/runs/*/deposit_h", "m", "[cell] nominal run's deposit thickness (group AR_<ar>); attribute stop_reason", ""},
                  {"/runs/*/time", "s", "[sample] nominal run's sample times", ""},
                  {"/runs/*/front_s", "m", "[sample] nominal run's front along s", ""}});
    addMetrics(f, kMetrics1D);
    return f;
  }();
  return l;
}

const FileLayout& compareLayout2D() {
  static const FileLayout l = [] {
    FileLayout f{"compare-2d", "compare.h5", "granflow compare (2-D scene)", perArDocs("reach_length_m", "domain")};
    f.datasets.insert(f.datasets.end(), {
                  {"/initial/h", "m", "[y, x] released thickness normal to the bed (nominal volume)", ""},
                  {"/runs/*/peak_depth", "m", "[y, x] nominal run's peak thickness (group AR_<ar>)", ""},
                  {"/runs/*/exceedance", "1", "[y, x] fraction of the runs whose peak thickness exceeded threshold_m", ""}});
    for (const auto& d : runoutLayout2D().datasets)
      if (d.path.rfind("/mesh/", 0) == 0) f.datasets.push_back(d);
    addMetrics(f, kMetrics2D);
    return f;
  }();
  return l;
}

namespace {

// The contract tables (docs/data-contracts.md) as a steady.h5, hstop.h5 or calibration.h5 holds them.
std::vector<DatasetDoc> steadyTableDocs(const std::string& when) {
  return {{"/steady/AR", "1", "[row] aspect ratio", when},
          {"/steady/theta_deg", "deg", "[row] slope angle", when},
          {"/steady/H", "d", "[row] settled thickness", when},
          {"/steady/h", "d", "[row] flow thickness h = 2 sum z_i / n", when},
          {"/steady/u", "sqrt(g d)", "[row] mean velocity along the slope", when},
          {"/steady/h_err", "d", "[row] standard error of h (0: unknown)", when},
          {"/steady/u_err", "sqrt(g d)", "[row] standard error of u (0: unknown)", when}};
}

std::vector<DatasetDoc> hstopTableDocs(const std::string& when) {
  return {{"/hstop/AR", "1", "[row] aspect ratio", when},
          {"/hstop/H", "d", "[row] layer thickness, taken as h_stop", when},
          {"/hstop/theta_stop_deg", "deg", "[row] stopping angle", when},
          {"/hstop/theta_stop_err", "deg", "[row] its error: half the final bracket (0: unknown)", when}};
}

std::vector<DatasetDoc> calibrationDocs() {
  return {{"/calibration/AR", "1", "[AR] aspect ratio", ""},
          {"/calibration/theta1", "deg", "[AR] theta1 of h_stop(theta) (Eq. 1)", ""},
          {"/calibration/theta1_err", "deg", "[AR] its standard error", ""},
          {"/calibration/theta2", "deg", "[AR] theta2 of h_stop(theta) (Eq. 1)", ""},
          {"/calibration/theta2_err", "deg", "[AR] its standard error", ""},
          {"/calibration/A", "1", "[AR] A of h_stop/d = A (tan theta2 - tan theta)/(tan theta - tan theta1)", ""},
          {"/calibration/A_err", "1", "[AR] its standard error", ""},
          {"/calibration/beta", "1", "[AR] slope beta of Fr = beta h/h_stop - gamma (Eq. 2)", ""},
          {"/calibration/beta_err", "1", "[AR] its standard error", ""},
          {"/calibration/gamma", "1", "[AR] offset gamma of Eq. 2", ""},
          {"/calibration/gamma_err", "1", "[AR] its standard error", ""},
          {"/calibration/theta3", "deg", "[AR] start angle theta3 (NaN: unknown)", ""},
          {"/calibration/theta3_err", "deg", "[AR] its error (NaN: unknown)", ""},
          {"/calibration/hstop_covariance", "deg, deg, 1",
           "[AR, 3, 3] covariance of (theta1, theta2, A); attributes order, full", ""},
          {"/sigmoid/parameters", "1", "[4] A0, A1, A2, p of the beta(AR) sigmoid (Eq. 4)", "with a sigmoid"},
          {"/sigmoid/covariance", "1", "[4, 4] their covariance", "with a sigmoid"}};
}

}  // namespace

const FileLayout& demLayout() {
  static const FileLayout l{
      "dem",
      "dem.h5",
      "granflow dem (a chute run of the DEM engine; lengths in d, times in tau = sqrt(d/g))",
      {{"/time_series/t", "tau", "[sample] time", ""},
       {"/time_series/kinetic_energy", "m g d", "[sample] kinetic energy per flowing particle", ""},
       {"/time_series/u", "sqrt(g d)", "[sample] mean velocity along the slope", ""},
       {"/time_series/h", "d", "[sample] flow thickness h = 2 sum z / n", ""},
       {"/time_series/phase", "1", "[sample] 0 pluviation, 1 acceleration, 2 flow at theta", ""},
       {"/particles/all/position/value", "d", "[snapshot, particle, 3] sphere centres x, y, z", ""},
       {"/particles/all/velocity/value", "sqrt(g d)", "[snapshot, particle, 3] sphere velocities", ""},
       {"/particles/all/omega/value", "1/tau", "[snapshot, particle, 3] angular velocities", ""},
       {"/particles/all/orientation/value", "1", "[snapshot, particle, 4] unit quaternion (w, x, y, z) of each sphere's body", "rods"},
       {"/particles/all/axis/value", "1", "[snapshot, particle, 3] unit rod axis of each sphere's body in space (the base: x)", "rods"},
       {"/particles/all/*/time", "tau", "[snapshot] snapshot times", ""},
       {"/particles/all/*/step", "1", "[snapshot] snapshot steps", ""},
       {"/particles/all/radius", "d", "[particle] sphere radii", ""},
       {"/particles/all/body", "1", "[particle] rigid body of each sphere (-1: the base)", ""},
       {"/particles/all/fixed", "flag", "[particle] 1: a base sphere", ""},
       {"/particles/all/box/edges", "d", "[3] periodic box L, W and height", ""}}};
  return l;
}

const FileLayout& steadyLayout() {
  static const FileLayout l = [] {
    FileLayout f{"steady",
                 "steady.h5",
                 "granflow steady (a steady-flow run; lengths in d, times in tau = sqrt(d/g))",
                 {{"/time_series/t", "tau", "[sample] time", ""},
                  {"/time_series/u", "sqrt(g d)", "[sample] mean velocity along the slope", ""},
                  {"/time_series/h", "d", "[sample] flow thickness h = 2 sum z / n", ""},
                  {"/time_series/kinetic_energy", "m g d", "[sample] kinetic energy per flowing particle", ""},
                  {"/profiles/z", "d", "[layer] layer centres above the base", "with profiles"},
                  {"/profiles/u", "sqrt(g d)", "[layer] velocity along the slope", "with profiles"},
                  {"/profiles/omega_y", "1/tau", "[layer] mean spin about y", "with profiles"},
                  {"/profiles/gamma_dot", "1/tau", "[layer] shear rate du/dz", "with profiles"},
                  {"/profiles/phi", "1", "[layer] solid volume fraction", "with profiles"},
                  {"/profiles/temperature", "g d", "[layer] granular temperature", "with profiles"},
                  {"/profiles/sxx", "m g / d^2", "[layer] stress xx, compressive positive", "with profiles"},
                  {"/profiles/syy", "m g / d^2", "[layer] stress yy", "with profiles"},
                  {"/profiles/szz", "m g / d^2", "[layer] stress zz", "with profiles"},
                  {"/profiles/sxz", "m g / d^2", "[layer] shear stress xz", "with profiles"},
                  {"/profiles/mu", "1", "[layer] |sxz| / szz", "with profiles"},
                  {"/profiles/I", "1", "[layer] inertial number gamma_dot d / sqrt(szz / rho_p)", "with profiles"},
                  {"/profiles/u_err", "sqrt(g d)", "[layer] standard error of u (block averages of the snapshots; NaN: fewer than two)", "with profiles"},
                  {"/profiles/phi_err", "1", "[layer] standard error of phi", "with profiles"},
                  {"/profiles/omega_y_err", "1/tau", "[layer] standard error of omega_y", "with profiles"},
                  {"/profiles/mu_err", "1", "[layer] standard error of mu (that of the snapshots' sxz / szz; NaN: fewer than two with stress, as in a layer of a few grains above the surface)", "with profiles"},
                  {"/orientation/angle_deg", "deg", "[bin] bin centres on (-90, 90]", "with orientation"},
                  {"/orientation/pdf_alpha_xz", "1/deg", "[bin] pdf of the director angle in the x-z plane",
                   "with orientation"},
                  {"/orientation/pdf_alpha_xy", "1/deg", "[bin] pdf of the director angle in the x-y plane",
                   "with orientation"}}};
    for (const auto& d : steadyTableDocs("when steady")) f.datasets.push_back(d);
    return f;
  }();
  return l;
}

const FileLayout& hstopLayout() {
  static const FileLayout l = [] {
    FileLayout f{"hstop",
                 "hstop.h5",
                 "granflow hstop (an h_stop bisection; lengths in d, times in tau = sqrt(d/g))",
                 {{"/trials/theta_deg", "deg", "[trial] slope angle", ""},
                  {"/trials/flowing", "flag", "[trial] 1: the layer flowed", ""},
                  {"/trials/still_decelerating", "flag", "[trial] 1: classified at observe_tau while decelerating", ""},
                  {"/trials/creeping", "flag", "[trial] 1: not flowing, moving below creep_froude", ""},
                  {"/trials/ke_per_particle", "m g d", "[trial] kinetic energy per flowing particle, last window", ""},
                  {"/trials/u_window", "sqrt(g d)", "[trial] mean velocity over the last window", ""},
                  {"/trials/u", "sqrt(g d)", "[trial] velocity at the decision", ""},
                  {"/trials/h", "d", "[trial] flow thickness at the decision", ""},
                  {"/trials/tau", "tau", "[trial] time spent at theta", ""}}};
    for (const auto& d : hstopTableDocs("")) f.datasets.push_back(d);
    return f;
  }();
  return l;
}

const FileLayout& calibrationFitLayout() {
  static const FileLayout l = [] {
    FileLayout f{"calibration-fit", "calibration.h5", "granflow fit and granflow campaign run (the fitted calibration)", {}};
    f.datasets = calibrationDocs();
    f.datasets.push_back({"/calibration/beta_pjfr", "1", "[AR] PJFR slope (Eq. 9)", ""});
    f.datasets.push_back({"/calibration/beta_pjfr_err", "1", "[AR] its standard error", ""});
    for (const auto& d : steadyTableDocs("")) f.datasets.push_back({d.path, d.units, "the fitted campaign: " + d.description, ""});
    for (const auto& d : hstopTableDocs("")) f.datasets.push_back({d.path, d.units, "the fitted campaign: " + d.description, ""});
    return f;
  }();
  return l;
}

const FileLayout& calibrationReportLayout() {
  static const FileLayout l = [] {
    FileLayout f{"calibration-report", "calibration.h5", "granflow calibration (a calibration and its curves)", {}};
    f.datasets = calibrationDocs();
    f.datasets.push_back({"/report/beta/AR", "1", "[point] AR grid of the beta(AR) curve", ""});
    f.datasets.push_back({"/report/beta/beta", "1", "[point] beta(AR) of the calibration (the sigmoid, Eq. 4, or the rows)", ""});
    f.datasets.push_back({"/report/beta/beta_err", "1", "[point] its standard error from the sigmoid's covariance (NaN: rows)", ""});
    f.datasets.push_back({"/report/hstop/AR", "1", "[AR] aspect ratios of the curves", ""});
    f.datasets.push_back({"/report/hstop/theta_deg", "deg", "[angle] slope angles", ""});
    f.datasets.push_back({"/report/hstop/hstop", "d", "[AR, angle] h_stop(theta) (Eq. 1; NaN where it is not finite)", ""});
    f.datasets.push_back({"/report/mu_map/mu_b", "1", "[h, Fr] basal friction of the scene's law; attributes law, axes", ""});
    return f;
  }();
  return l;
}

std::vector<const FileLayout*> outputLayouts() {
  return {&runoutLayout1D(), &runoutLayout2D(), &compareLayout1D(), &compareLayout2D(), &demLayout(),
          &steadyLayout(),   &hstopLayout(),    &calibrationFitLayout(), &calibrationReportLayout()};
}

const std::vector<std::string>& attributeUnitSuffixes() {
  static const std::vector<std::string> s{"m", "s", "deg", "m_s", "m2", "m3", "kg_m3", "d", "tau", "per_s"};
  return s;
}

const std::vector<UnitlessAttribute>& unitlessAttributes() {
  static const std::vector<UnitlessAttribute> n{
      // Every file's run record and layout.
      {"command", "text: the command line"},
      {"scene", "text: the resolved scene (TOML)"},
      {"code_version", "text: git describe of the build"},
      {"created", "text: UTC time the file was written"},
      {"layout", "text: this page's section for the file"},
      {"threads", "count: threads the run used"},
      {"unit", "text: the unit of a DEM snapshot group's values (d, sqrt(g d), 1/tau)"},
      // Counts and flags.
      {"particles", "count: flowing spheres"},
      {"base_particles", "count: fixed base spheres"},
      {"steps", "count: time steps"},
      {"steps_this_process", "count: time steps taken by this process (a resumed run's part)"},
      {"pluviation_steps", "count: steps of the run's own pluviation"},
      {"samples", "count: snapshots averaged"},
      {"runs", "count: runs in the study"},
      {"rhs_evaluations", "count: right-hand side evaluations"},
      {"implicit_rhs_evaluations", "count: implicit right-hand side evaluations"},
      {"nonlinear_iterations", "count: Newton iterations"},
      {"linear_iterations", "count: linear solver iterations"},
      {"error_test_failures", "count: steps rejected by the error test"},
      {"resizes", "count: times the 2-D active set grew"},
      {"tile_size", "count: cells per side of an active-set tile"},
      {"dimensions", "count: 1 or 2, the solver's dimensions"},
      {"at_rest", "flag: the material came to rest before t_end"},
      {"runout_is_lower_bound", "flag: material left the domain, so the runout is at least this"},
      {"u_block_converged", "flag: u's block-average error reached a plateau"},
      {"active_set", "flag: the 2-D solver worked on the wet cells only"},
      {"full", "text: whether the covariance was fitted or reconstructed from marginal errors, and how"},
      // Dimensionless numbers.
      {"cfl", "1: Courant number of the explicit steps"},
      {"rtol", "1: relative tolerance of the adaptive methods"},
      {"atol", "absolute tolerance of the adaptive methods, in each state component's own unit (h: m, q: m^2/s)"},
      {"froude", "1: Fr = u / sqrt(g h) of the steady flow (u in sqrt(g d), h in d)"},
      {"froude_err", "1: its standard error"},
      {"k_omega", "1: slope of omega_y against the shear rate"},
      {"k_omega_err", "1: its standard error"},
      {"mu_bulk", "1: mean |sxz| / szz over the included layers"},
      {"S_xz", "1: orientational order parameter of the x-z directors"},
      {"S_xy", "1: orientational order parameter of the x-y directors"},
      {"volume_balance_error", "1: (V_end + V_out - V_0) / V_0"},
      {"outflow_fraction", "1: the release's volume that left the domain"},
      {"final_kinetic_energy_fraction", "1: kinetic energy at the end over its peak"},
      // Text.
      {"status", "text: steady, not_steady or stopped"},
      {"stop_reason", "text: why the run ended"},
      {"note", "text: what the summary's numbers mean for this run"},
      {"outflow_through", "text: the domain edges material left through, or none"},
      {"method", "text: the time integration method"},
      {"friction_law", "text: the basal friction law and its parameters"},
      {"uncertainty", "text: what the compare's Monte Carlo samples vary"},
      {"surface", "text: the 2-D topography"},
      {"box", "text: the DEM box (L, W in d, periodicity)"},
      {"warm_start_from", "text: the checkpoint a steady run started from, or empty"},
      {"resumed_from", "text: the checkpoint a run was resumed from, or empty"},
      {"deprecated", "text: what replaces a group kept for one release"},
      {"source", "text: where the calibration came from"},
      {"order", "text: the order of a covariance's rows"},
      {"law", "text: the friction law of a map"},
      {"axes", "text: the axes of a map"},
      {"dem", "text: the terrain's elevation raster"},
      {"dem_file", "text: its path"},
      {"release", "text: the release polygon file"},
      {"path", "text: the avalanche path file"},
      {"crs", "text: the coordinate reference system's name"},
      {"crs_wkt", "text: the coordinate reference system (WKT)"},
      {"dem_file_digest", "text: size and FNV-1a 64-bit digest of the elevation raster"},
      {"release_file_digest", "text: size and FNV-1a 64-bit digest of the release file (with its sidecars)"},
      {"path_file_digest", "text: size and FNV-1a 64-bit digest of the path file (with its sidecars)"},
      {"profile_file_digest", "text: size and FNV-1a 64-bit digest of the 1-D profile file"},
  };
  return n;
}

bool attributeNameStatesUnit(const std::string& name) {
  const auto& names = unitlessAttributes();
  if (std::find_if(names.begin(), names.end(), [&](const UnitlessAttribute& a) { return a.name == name; }) != names.end())
    return true;
  for (const auto& suffix : attributeUnitSuffixes())
    if (name.size() > suffix.size() + 1 && name.compare(name.size() - suffix.size() - 1, std::string::npos, "_" + suffix) == 0)
      return true;
  return false;
}

std::string outputLayoutsMarkdown() {
  std::ostringstream m;
  m << "# HDF5 output layouts\n\n"
    << "Generated by `granflow layouts` from `apps/lib/src/OutputLayout.cpp`, the table the writer itself\n"
    << "uses: every dataset below carries the attributes `units` and `description` shown here, and the\n"
    << "file's root attribute `layout` names its section. A test runs each command and checks its files\n"
    << "against this page both ways. Checkpoints (`checkpoints/*.h5`, restart state read only by granflow)\n"
    << "are not listed.\n\n"
    << "Conventions: shapes in brackets, slowest index first ([time, y, x]; rows south first); `1` is\n"
    << "dimensionless, `flag` is 0 or 1. Attributes cannot carry attributes: an attribute's unit is\n"
    << "the suffix of its name (";
  for (std::size_t i = 0; i < attributeUnitSuffixes().size(); ++i) m << (i ? ", " : "") << "`_" << attributeUnitSuffixes()[i] << "`";
  m << "; `_d` and `_tau` are the DEM's particle diameter and sqrt(d/g), `_per_s` a rate), and the\n"
    << "names without one are those listed at the end of this page. Every file's root carries `command`,\n"
    << "`scene`, `code_version`, `threads`, `wall_time_s`, `created` and `layout`.\n";
  for (const FileLayout* l : outputLayouts()) {
    m << "\n## `" << l->file << "` (" << l->id << ")\n\n" << "Written by " << l->commands << ".\n\n"
      << "| dataset | units | description | written |\n|---|---|---|---|\n";
    for (const auto& d : l->datasets)
      m << "| `" << d.path << "` | " << d.units << " | " << d.description << " | " << (d.when.empty() ? "always" : d.when)
        << " |\n";
  }
  m << "\n## Attributes without a unit suffix\n\n"
    << "A test checks every attribute of every file above against this list and the suffixes.\n\n"
    << "| attribute | meaning |\n|---|---|\n";
  for (const auto& a : unitlessAttributes()) m << "| `" << a.name << "` | " << a.meaning << " |\n";
  return m.str();
}

}  // namespace granflow::app
