// Every scene section and key granflow reads: type, unit, default, allowed range and meaning.
// This is the one place defaults live; `granflow keys` prints it and docs/scene-keys.md is
// generated from it (`granflow keys --markdown > docs/scene-keys.md`; a test checks they agree).
#include "granflow/app/FidelityPresets.hpp"
#include "granflow/app/Scene.hpp"

namespace granflow::app {
namespace {

KeySpec real(std::string name, std::string def, double lo, double hi, std::string unit,
             std::string doc, bool loOpen = false, bool hiOpen = false) {
  KeySpec k;
  k.name = std::move(name);
  k.kind = KeyKind::Real;
  k.defaultValue = std::move(def);
  k.min = lo;
  k.max = hi;
  k.minExclusive = loOpen;
  k.maxExclusive = hiOpen;
  k.unit = std::move(unit);
  k.doc = std::move(doc);
  return k;
}

KeySpec integer(std::string name, std::string def, double lo, double hi, std::string doc) {
  KeySpec k = real(std::move(name), std::move(def), lo, hi, "", std::move(doc));
  k.kind = KeyKind::Integer;
  return k;
}

KeySpec list(std::string name, std::string def, double lo, double hi, std::string unit, std::string doc) {
  KeySpec k = real(std::move(name), std::move(def), lo, hi, std::move(unit), std::move(doc));
  k.kind = KeyKind::RealList;
  return k;
}

KeySpec choice(std::string name, std::string def, std::vector<std::string> choices, std::string doc) {
  KeySpec k;
  k.name = std::move(name);
  k.kind = KeyKind::Choice;
  k.defaultValue = "\"" + def + "\"";
  k.choices = std::move(choices);
  k.doc = std::move(doc);
  return k;
}

KeySpec text(std::string name, std::string def, std::string doc) {
  KeySpec k;
  k.name = std::move(name);
  k.kind = KeyKind::String;
  k.defaultValue = "\"" + def + "\"";
  k.doc = std::move(doc);
  return k;
}

KeySpec flag(std::string name, bool def, std::string doc) {
  KeySpec k;
  k.name = std::move(name);
  k.kind = KeyKind::Bool;
  k.defaultValue = def ? "true" : "false";
  k.doc = std::move(doc);
  return k;
}

std::vector<SectionSpec> build() {
  std::vector<SectionSpec> s;
  s.push_back({"calibration",
               "Where the flow rule comes from and how it is evaluated between AR rows.",
               {text("source", "embedded",
                     "\"embedded\" (paper Table 2 + refitted Eq. 4) or a calibration.csv / "
                     "calibration.h5 written by `granflow fit` (path relative to the working "
                     "directory)"),
                choice("beta_source", "auto", {"auto", "sigmoid", "rows"},
                       "beta(AR) from the Eq. 4 sigmoid (auto: where the calibration has >= 5 "
                       "AR rows) or interpolated linearly between rows"),
                flag("extrapolate", false,
                     "allow AR outside the calibrated range (holds the end row's h_stop curve)"),
                real("theta3_offset_deg", "1.2", 0.0, 20.0, "deg",
                     "theta3 - theta1 of the Pouliquen-Forterre start law where the calibration "
                     "has no theta3 (1.2 deg: P&F 2002 glass beads)", false, true),
                real("gamma", "", -1.0, 1.0, "",
                     "override the Fr intercept gamma of Eq. 2 / Eq. 7 for every AR "
                     "(unset: the calibration's, 0 for Table 2)")}});
  s.push_back({"material",
               "The flowing material: its basal friction law mu_b and particle size.",
               {choice("law", "pouliquen_forterre", {"coulomb", "voellmy", "eq7", "pouliquen_forterre"},
                       "coulomb: constant mu; voellmy: mu + u^2/(xi h cos theta); eq7: paper Eq. 7; "
                       "pouliquen_forterre: P&F 2002 with static and intermediate branches"),
                real("ar", "1.0", 1.0, 10.0, "", "particle aspect ratio for eq7 and pouliquen_forterre"),
                real("d_m", "0.0005", 1e-5, 1.0, "m",
                     "volume-equivalent particle diameter d (the flow rule sees h/d)"),
                real("mu", "0.4", 0.0, 10.0, "", "friction coefficient of coulomb and voellmy"),
                real("xi", "1000.0", 0.0, 1e6, "m/s^2", "Voellmy turbulence coefficient", true),
                real("kappa", "0.001", 0.0, 1.0, "",
                     "exponent of the P&F intermediate branch (Fr/(beta-gamma))^kappa", true)}});
  s.push_back({"calibration_report",
               "The main job before runout exists: what `granflow calibration` draws.",
               {list("ar", "[1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 2.0, 2.5, 3.0]", 1.0, 10.0, "",
                     "aspect ratios whose h_stop(theta) curves are drawn"),
                real("map_h_max", "40.0", 0.0, 1e6, "d", "largest thickness of the mu_b(h, Fr) map (drawn for [material] law and ar)", true),
                real("map_froude_max", "1.5", 0.0, 100.0, "", "largest Froude number of the mu_b map", true),
                real("theta_max_deg", "45.0", 0.0, 90.0, "deg",
                     "largest slope angle of the h_stop figure", true, true)}});
  s.push_back({"topography",
               "The bed along the slope-aligned coordinate s (m from the top of the domain).",
               {choice("kind", "slope_to_plane", {"slope_to_plane", "profile", "inclined_plane", "parabolic_chute", "bowl", "raster"},
                       "1-D: slope_to_plane: a plane slope, a circular transition, a horizontal "
                       "runout plane; profile: a terrain profile from profile_file. 2-D (with [grid]): "
                       "inclined_plane: slope_to_plane as a surface (runout_length_m 0: no runout plane); "
                       "parabolic_chute: z = drop_m (1 - xi/chute_length_m)^2, flat beyond, with a lateral "
                       "parabolic channel; bowl: an elliptic paraboloid. The fall line (xi) runs from the "
                       "grid origin at azimuth_deg to the x axis; raster: a DEM (dem_file) on its own grid and CRS"),
                real("slope_angle_deg", "32.0", 0.0, 89.0, "deg", "slope angle theta_s", true, false),
                real("slope_length_m", "1.5", 0.0, 1e6, "m", "length of the plane slope along s", true),
                real("transition_radius_m", "0.2", 0.0, 1e6, "m",
                     "radius of the circular transition (0: a kink)"),
                real("runout_length_m", "2.0", 0.0, 1e6, "m", "length of the horizontal runout plane"),
                text("profile_file", "",
                     "CSV with columns x,z (m): horizontal distance (increasing) and elevation, "
                     "for kind = \"profile\""),
                real("azimuth_deg", "0.0", -360.0, 360.0, "deg", "2-D: angle of the fall line to the grid x axis"),
                real("drop_m", "10.0", 0.0, 1e5, "m", "parabolic_chute: height of its top above the flat", true),
                real("chute_length_m", "40.0", 0.0, 1e6, "m", "parabolic_chute: horizontal length of the parabola", true),
                real("channel_radius_m", "0.0", 0.0, 1e9, "m",
                     "parabolic_chute: radius of curvature of the lateral channel at its axis (0: no channel)"),
                real("bowl_radius_x_m", "20.0", 0.0, 1e9, "m", "bowl: radius of curvature along the fall line", true),
                real("bowl_radius_y_m", "20.0", 0.0, 1e9, "m", "bowl: radius of curvature across it", true),
                text("dem_file", "",
                     "raster: the DEM, any raster GDAL reads (GeoTIFF, ESRI ASCII grid .asc), band 1, elevations "
                     "in m; nodata cells are outside the domain (mass reaching them leaves the run and is "
                     "reported). A relative path is relative to the scene file")}});
  s.push_back({"grid",
               "2-D runs: the horizontal raster (grid coordinates; the fall line starts at the origin). "
               "For topography.kind = \"raster\" the grid is the DEM's, in its CRS: cell_size_m resamples it "
               "(GDAL, average) and the four edges, if all set, crop it; unset, the DEM's own.",
               {real("cell_size_m", "0.05", 0.0, 1e4, "m", "cell size (square cells)", true),
                real("x_min_m", "-1.0", -1e9, 1e9, "m", "west edge"),
                real("x_max_m", "4.0", -1e9, 1e9, "m", "east edge"),
                real("y_min_m", "-1.5", -1e9, 1e9, "m", "south edge"),
                real("y_max_m", "1.5", -1e9, 1e9, "m", "north edge"),
                integer("tile_size", "16", 8, 1024,
                        "cells per side of a tile; only tiles with material and a ring around them are computed"),
                flag("active_set", true, "compute only the active tiles (false: the whole grid; same results, bitwise)")}});
  s.push_back({"release",
               "The released mass (per unit width).",
               {choice("shape", "cap", {"cap", "box", "elliptic_cap", "rectangle", "polygon", "raster"},
                       "1-D: cap: Savage-Hutter parabolic cap h = (3V/4l)(1 - xi^2); box: uniform depth "
                       "V/length. 2-D: elliptic_cap: h = h0 (1 - (s/a)^2 - (eta/b)^2) with s the arc length "
                       "down the fall line from the centre, eta across; rectangle: uniform depth. On a raster "
                       "DEM: polygon: the polygons of file (any OGR vector format, reprojected to the DEM's CRS), "
                       "every cell whose centre lies inside taking the thickness; raster: a thickness raster "
                       "(file) warped onto the DEM's grid. Thickness normal to the bed"),
                real("volume_m2", "0.00133", 0.0, 1e9, "m^2", "1-D: released volume per unit width V", true),
                real("volume_m3", "0.1", 0.0, 1e12, "m^3",
                     "2-D: released volume (sum of h / cos(theta) over the cells; the rasterised release is scaled to it)", true),
                real("center_m", "0.2", 0.0, 1e7, "m", "position of the release centre along s (2-D: arc length down the fall line)"),
                real("center_across_m", "0.0", -1e7, 1e7, "m", "2-D: position of the centre across the fall line"),
                real("length_m", "0.2", 0.0, 1e6, "m", "release length along s (cap: 2 l; elliptic_cap: 2 a)", true),
                real("width_m", "0.2", 0.0, 1e6, "m", "2-D: release width across the fall line (elliptic_cap: 2 b)", true),
                text("file", "", "polygon, raster: the release file (relative to the scene file)"),
                text("thickness_attribute", "thickness", "polygon: the attribute holding each polygon's thickness (m)"),
                real("thickness_m", "0.0", 0.0, 1e4, "m", "polygon: one thickness for every polygon (0: from thickness_attribute)")}});
  s.push_back({"model",
               "Depth-averaged model parameters (paper Eq. 6).",
               {real("alpha", "1.0", 1.0, 2.0, "", "momentum shape factor (1: plug flow, 1.25: Bagnold profile)"),
                real("K", "1.0", 0.0, 10.0, "", "earth-pressure coefficient", true),
                real("gravity", "9.81", 0.0, 100.0, "m/s^2", "gravitational acceleration", true),
                flag("curvature", false, "add the centripetal term u^2 * curvature to the basal normal stress")}});
  s.push_back({"numerics",
               "Finite volumes and time integration.",
               {integer("cells", "1000", 4, 1e7, "number of finite-volume cells over the topography"),
                choice("flux", "hll", {"hll", "rusanov"}, "approximate Riemann solver"),
                choice("limiter", "minmod", {"minmod", "vanleer", "none"},
                       "MUSCL slope limiter (none: first order)"),
                choice("method", "ssprk3", {"ssprk3", "ssprk2", "euler", "erk_adaptive", "imex", "cvode"},
                       "time integrator (SUNDIALS): ssprk3/ssprk2/euler: ERKStep, fixed CFL step, "
                       "friction projection; erk_adaptive: ERKStep Bogacki-Shampine 3(2) with CFL "
                       "stability limit; imex: ARKStep with implicit regularised friction; cvode: "
                       "CVODE BDF with regularised friction"),
                real("cfl", "0.45", 0.0, 1.0, "", "CFL number (<= 0.5 keeps h >= 0 with MUSCL)", true),
                real("max_step_s", "0.05", 0.0, 1e4, "s", "largest time step", true),
                real("rtol", "1e-4", 0.0, 1.0, "", "relative tolerance (erk_adaptive, imex, cvode)", true),
                real("atol_fraction", "1e-6", 0.0, 1.0, "",
                     "absolute tolerance as a fraction of the release's mean depth (adaptive methods)", true),
                real("regularisation_velocity_m_s", "0.001", 0.0, 100.0, "m/s",
                     "velocity scale eps of the regularised friction u/sqrt(u^2 + eps^2) (imex, cvode)", true)}});
  s.push_back({"run",
               "How long to run, when to stop, what to record.",
               {real("t_end_s", "60.0", 1e-4, 1e8, "s", "never run past this time (from 0.1 ms: SUNDIALS cannot step to an end closer to the start)"),
                real("stop_ke_fraction", "1e-6", 0.0, 1.0, "",
                     "stop when the kinetic energy after its peak falls below this fraction of "
                     "the peak (the run also stops at static equilibrium: every cell at rest, "
                     "every face held by friction)", false, true),
                real("output_interval_s", "0.1", 1e-6, 1e6, "s", "time between snapshots (from 1 us)"),
                real("edge_volume_fraction", "0.01", 0.0, 0.5, "",
                     "front (rear): the position with this fraction of the volume downslope "
                     "(upslope) of it; robust to the thin h_stop layer a flow leaves behind", true),
                real("arrival_depth_fraction", "0.01", 0.0, 1.0, "",
                     "a station is reached when h exceeds this fraction of the release's "
                     "maximum depth", true, true),
                list("stations_m", "[]", 0.0, 1e7, "m", "positions along s where arrival times are recorded")}});
  s.push_back({"compare",
               "`granflow compare`: one release for several aspect ratios, with Monte Carlo error bars "
               "(material.ar is replaced by each value of ar_list).",
               {list("ar_list", "[1.0, 1.2, 1.3, 1.4, 1.5, 2.0, 3.0]", 1.0, 10.0, "", "aspect ratios to compare"),
                integer("samples", "32", 0, 100000,
                        "Monte Carlo samples per AR for the error bars (0: nominal runs only)"),
                integer("seed", "1", 0, 1e18, "random seed of the Monte Carlo draws"),
                flag("calibration_uncertainty", true,
                     "sample the calibration (theta1, theta2, A with full or reconstructed covariance; "
                     "the beta sigmoid with its covariance)"),
                real("volume_rel_err", "0.05", 0.0, 0.5, "", "relative standard deviation of the release volume"),
                real("d_rel_err", "0.1", 0.0, 0.5, "", "relative standard deviation of the particle diameter d")}});
  s.push_back({"chute",
               "`granflow dem`, `hstop`, `steady`: the periodic rough incline of spheres (units of d, m, g; tau = sqrt(d/g)).",
               {real("ar", "1.0", 1.0, 3.0, "", "aspect ratio: 1 polydisperse spheres, > 1 rods of P equal spheres (docs/physics.md §2)"),
                integer("spheres_per_rod", "0", 0, 50, "P for rods (0: the rule 1 + ceil(2 (AR - 1)); an override must keep s < 2r)"),
                real("length_d", "20.0", 2.0, 1e4, "l_a", "periodic length L along the flow, in particle lengths (d for spheres)", true),
                real("width_d", "5.0", 2.0, 1e4, "l_a", "periodic width W, in particle lengths", true),
                real("thickness_d", "20.0", 0.0, 1e3, "d", "settled thickness H = 2<z> at theta = 0 (target)", true),
                real("diameter_min", "0.9", 0.1, 10.0, "d", "smallest sphere diameter (uniform in [min, max])"),
                real("diameter_max", "1.1", 0.1, 10.0, "d", "largest sphere diameter"),
                real("packing_fraction", "0.58", 0.3, 0.74, "", "settled packing fraction used to pick the particle count"),
                integer("seed", "1", 0, 1e18, "random seed of the initial column"),
                real("theta_deg", "25.0", 0.0, 89.0, "deg", "slope angle of the run"),
                flag("accelerate", true, "accelerate at accelerate_angle_deg for accelerate_time_tau before theta"),
                real("accelerate_angle_deg", "60.0", 0.0, 89.0, "deg", "angle of the acceleration phase"),
                real("accelerate_time_tau", "16.0", 0.0, 1e6, "tau", "duration of the acceleration phase"),
                real("settle_max_tau", "200.0", 0.0, 1e7, "tau", "longest pluviation/settling at theta = 0", true),
                real("t_end_tau", "100.0", 0.0, 1e8, "tau", "duration of the run at theta", true),
                real("snapshot_interval_tau", "10.0", 0.0, 1e8, "tau",
                     "granflow dem: time between particle snapshots in dem.h5 (0: the final state only)"),
                real("checkpoint_interval_tau", "25.0", 0.0, 1e8, "tau",
                     "granflow dem, steady, hstop: time between checkpoints in <output.dir>/checkpoints (the last two kept; 0: none)"),
                real("sample_interval_tau", "0.5", 0.0, 1e6, "tau", "time between time-series samples (granflow steady: at most average_tau / 64)", true)}});
  s.push_back({"hstop",
               "`granflow hstop`: for the chute's H, accelerate (accelerate_tau, the preset's unless set here) at "
               "[chute] accelerate_angle_deg, drop to theta, classify; bisect theta. Stopped: the mean velocity u "
               "along the slope averaged over the last window_tau is below stopped_u (the bed may still rattle). "
               "Flowing: after two windows u is above 10 stopped_u and its least-squares change over the last window "
               "is above -deceleration_tolerance times its mean (steady or accelerating); creeping (not flowing): after two windows "
               "the Froude number of the window's u, u/sqrt(g h), is below creep_froude; a layer still decelerating "
               "at observe_tau counts as flowing if above stopped_u and is flagged. theta_stop = mean of the largest stopping and the smallest flowing angle, "
               "error half their distance. Keys unset take the preset's (" + presetDefaultsText("hstop") + ").",
               {real("theta_low_deg", "18.0", 0.0, 89.0, "deg", "low end of the bracket (must stop)", true),
                real("theta_high_deg", "30.0", 0.0, 89.0, "deg", "high end of the bracket (must flow)", true),
                real("resolution_deg", "0.25", 1e-6, 10.0, "deg", "bisect until the bracket is this narrow (from 1e-6 deg: no DEM trial resolves less, and doubles cannot bisect much below it)"),
                real("accelerate_tau", "", 0.0, 1e6, "tau", "acceleration at accelerate_angle_deg before each trial"),
                real("observe_tau", "", 0.0, 1e7, "tau", "longest time at theta before deciding", true),
                real("window_tau", "", 0.0, 1e6, "tau", "window over which the mean velocity u is averaged and its trend fitted", true),
                real("stopped_u", "5e-3", 0.0, 1.0, "sqrt(g d)", "mean velocity below which the layer has stopped", true),
                real("deceleration_tolerance", "0.05", 0.0, 1.0, "", "relative fall of the mean velocity u over a window still counted as flowing"),
                real("creep_froude", "", 0.0, 1.0, "", "window Froude number below which a moving layer is creeping, not flowing (0: no creep test)")}});
  s.push_back({"steady",
               "`granflow steady`: run at [chute] theta_deg until u and h are steady, then average. Steady: over "
               "the trailing trend_window_tau, the least-squares change of u and of h is below tolerance times "
               "their mean and either within 2 standard errors of zero or below tolerance/4. A run whose mean "
               "velocity falls below stopped_u (5 tau mean) has stopped; one that is not steady by "
               "max_tau is reported as not steady; neither is averaged. Windows unset take the preset's "
               "(" + presetDefaultsText("steady") + ").",
               {flag("accelerate", false, "start with [chute] accelerate_time_tau at accelerate_angle_deg"),
                real("max_tau", "", 0.0, 1e8, "tau", "longest approach to steady state", true),
                real("trend_window_tau", "", 0.0, 1e7, "tau", "trailing window of the steady-state test", true),
                real("tolerance", "", 0.0, 1.0, "", "allowed relative change over the window", true),
                real("average_tau", "", 0.0, 1e8, "tau", "averaging window once steady", true),
                real("stopped_u", "5e-3", 0.0, 1.0, "sqrt(g d)", "mean velocity below which the flow has stopped", true)}});
  s.push_back({"observables",
               "Optional measurements of `granflow steady`, over the averaging window (computed only when asked).",
               {flag("profiles", false,
                     "layer profiles of u, omega_y, shear rate, volume fraction, granular temperature, stress "
                     "(kinetic + contact) and local mu(I); the omega-gamma_dot slope k_omega"),
                flag("orientation", false,
                     "rods: director mean, order parameter S, preferred angle and PDFs of alpha_xz and alpha_xy "
                     "outside the excluded zones"),
                real("layer_d", "2.0", 0.0, 100.0, "d", "layer thickness", true),
                real("exclude_d", "2.0", 0.0, 100.0, "d", "excluded near the base and the free surface in summaries"),
                real("interval_tau", "0.5", 0.0, 1e6, "tau", "time between profile snapshots", true)}});
  s.push_back({"contact",
               "Linear spring-dashpot contact law (units of m, d, g), e = 0.56, mu = 0.5 unless set. Presets: " +
                   presetContactText() + "; dt keeps the paper's t_c/dt. Keys set here override the preset.",
               {choice("preset", "paper", {"paper", "fast", "smoke"}, "fidelity: contact parameters and protocol windows"),
                real("kn", "", 0.0, 1e9, "m g/d", "normal stiffness (unset: the preset's)", true),
                real("kt_over_kn", "1.0", 0.0, 10.0, "", "tangential stiffness k_t / k_n"),
                real("restitution", "0.56", 0.0, 1.0, "", "normal restitution e (restitution damping form)", true),
                real("mu", "0.5", 0.0, 10.0, "", "sliding friction coefficient"),
                real("ct", "0.0", 0.0, 1e6, "m/tau", "tangential damping"),
                choice("damping", "restitution", {"restitution", "gamma"},
                       "restitution: c_n = 2 zeta sqrt(m_eff k_n) from e; gamma: c_n = m_eff gamma_n (LAMMPS gran/hooke/history)"),
                real("gamma_n", "0.0", 0.0, 1e9, "1/tau", "normal damping rate for damping = \"gamma\""),
                real("dt_tau", "", 0.0, 1.0, "tau", "time step (unset: the preset's); refused above t_c/20", true)}});
  s.push_back({"campaign",
               "`granflow campaign`: a plan of h_stop and steady runs (the chute, contact and protocol sections are "
               "those of `granflow hstop` and `granflow steady`; each [[campaign.ar]] entry names one aspect ratio's "
               "runs), run to a calibration. Runs go to <output.dir>/runs/<id>/, the tables and the fit to <output.dir>.",
               {integer("replicas", "1", 1, 100,
                        "seeds per steady (theta, H) point: [chute] seed, seed + 1, ... (an h_stop H listed twice gets the next seed)"),
                integer("threads_per_run", "1", 1, 1024, "OpenMP threads of each run (recorded in the plan; results do not depend on the worker)"),
                flag("warm_start", false,
                     "per (AR, H, seed), a chain of steady runs in descending theta, each starting from the previous run's "
                     "final state (no pluviation, a shorter approach); cold: every run rains its own bed"),
                flag("fit", true,
                     "fit the flow rule when every run has finished (needs per AR >= 4 h_stop and >= 3 steady points; checked "
                     "by the plan)"),
                flag("fit_gamma", false, "fit the intercept: Fr = beta h/h_stop - gamma"),
                real("rate_sphere_steps_per_s", "", 0.0, 1e12, "1/s",
                     "cost model: sphere-steps per second of one thread (unset: measured from the campaign's finished runs, "
                     "else granflow's reference rate for this machine)", true)}});
  {
    SectionSpec ar{"campaign.ar",
                   "One aspect ratio's runs in a campaign (an array of tables: one [[campaign.ar]] entry per AR; the paper's "
                   "Table 1 lists theta and H per AR). --set campaign.ar[k].key=value changes entry k (from 0).",
                   {real("ar", "", 1.0, 3.0, "", "aspect ratio of this entry's runs ([chute] ar)"),
                    list("hstop_thickness_d", "[]", 0.0, 1e3, "d",
                         "settled thicknesses H of the h_stop runs (targets; a value listed twice is a second seed)"),
                    real("hstop_theta_low_deg", "", 0.0, 89.0, "deg", "low end of the bracket (unset: [hstop] theta_low_deg)", true),
                    real("hstop_theta_high_deg", "", 0.0, 89.0, "deg", "high end of the bracket (unset: [hstop] theta_high_deg)", true),
                    list("steady_theta_deg", "[]", 0.0, 89.0, "deg", "slope angles of the steady runs (grid with steady_thickness_d)"),
                    list("steady_thickness_d", "[]", 0.0, 1e3, "d", "thicknesses H of the steady runs (grid with steady_theta_deg)")}};
    ar.repeated = true;
    s.push_back(std::move(ar));
  }
  s.push_back({"maps",
               "2-D runs on a raster DEM: the hazard maps (GeoTIFF and ESRI ASCII grid in the DEM's georeference) "
               "and the runout along a path.",
               {real("depth_threshold_m", "0.05", 0.0, 1e3, "m",
                     "a cell is reached when h exceeds this (arrival_time, the farthest point reached, deposit "
                     "area); peak speed and pressure count only while h exceeds it", true),
                real("density_kg_m3", "200.0", 0.0, 1e5, "kg/m^3",
                     "flow density for peak_pressure = rho u^2 (200: AvaFrame's snow; 1500-2000 for debris or rock)", true),
                text("path_file", "",
                     "a polyline (OGR vector file, relative to the scene file) along which runout is measured; "
                     "empty: the steepest-descent line from the top of the release")}});
  s.push_back({"output",
               "Where results go.",
               {text("dir", "out", "output directory (created; files are written to temporary "
                                   "names and renamed when complete)"),
                flag("figures", true,
                     "write PNG figures (needs Debian's python3-matplotlib; without it a "
                     "warning is printed and the data are still written)")}});
  return s;
}

}  // namespace

const char* sectionReaders(std::string_view section) {
  // Named in the refusal of a section a command does not read, and in docs/scene-keys.md.
  static const std::pair<const char*, const char*> readers[] = {
      {"calibration", "granflow runout, compare, friction"}, {"material", "granflow runout, compare, friction"},
      {"calibration_report", "granflow calibration"},        {"topography", "granflow runout, compare"},     {"grid", "granflow runout (2-D)"}, {"maps", "granflow runout (2-D, raster DEM)"},
      {"release", "granflow runout, compare"},               {"model", "granflow runout, compare"},
      {"numerics", "granflow runout, compare"},              {"run", "granflow runout, compare"},
      {"compare", "granflow compare"},                       {"chute", "granflow dem, hstop, steady, campaign"},
      {"hstop", "granflow hstop, campaign"},                 {"steady", "granflow steady, campaign"},
      {"observables", "granflow steady, campaign"},          {"contact", "granflow dem, hstop, steady, campaign"},
      {"campaign", "granflow campaign"},                     {"campaign.ar", "granflow campaign"},
      {"output", "every command that writes files"}};
  for (const auto& [name, who] : readers)
    if (section == name) return who;
  return "";
}

const std::vector<SectionSpec>& sceneSchema() {
  static const std::vector<SectionSpec> schema = build();
  return schema;
}

}  // namespace granflow::app
