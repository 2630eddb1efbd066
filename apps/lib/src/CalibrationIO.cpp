#include "granflow/app/CalibrationIO.hpp"

#include <cmath>

#include "granflow/app/CsvTable.hpp"
#include "granflow/app/Hdf5File.hpp"
#include "granflow/app/InputError.hpp"
#include "granflow/app/Scene.hpp"
#include "granflow/flowrule/Error.hpp"

namespace granflow::app {

using flowrule::CalibrationRow;

namespace {

// A row granflow can use: finite values, AR within what runout accepts ([material] ar, 1-10), a
// symmetric positive semi-definite h_stop covariance. An error (and the covariance) may be
// infinite or NaN where `granflow fit` could not constrain a parameter (compare then refuses to
// sample the row).
// Checked on reading, so that a damaged calibration fails here by name, not deep in a compare.
void checkRow(const CalibrationRow& r, const std::string& where) {
  const double values[] = {r.AR, r.theta1Deg, r.theta2Deg, r.A, r.beta, r.gamma};
  for (double x : values)
    if (!std::isfinite(x)) throw InputError(where + ": a value is not finite");
  const double errors[] = {r.theta1Err, r.theta2Err, r.AErr, r.betaErr, r.gammaErr};
  bool unconstrained = false;
  for (double e : errors) unconstrained = unconstrained || !std::isfinite(e);
  if (!(r.AR >= 1.0 && r.AR <= 10.0)) throw InputError(where + ": AR = " + std::to_string(r.AR) + " is outside [1, 10]");
  if (r.hstopCovariance) {
    const Eigen::Matrix3d& m = *r.hstopCovariance;
    if (!m.allFinite()) {
      if (unconstrained) return;  // the fit's "unconstrained"
      throw InputError(where + ": the h_stop covariance is not finite (while the row's errors are)");
    }
    if ((m - m.transpose()).cwiseAbs().maxCoeff() > 1e-9 * std::max(1.0, m.cwiseAbs().maxCoeff()))
      throw InputError(where + ": the h_stop covariance is not symmetric");
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m);
    if (eig.eigenvalues().minCoeff() < -1e-9 * std::max(1.0, eig.eigenvalues().maxCoeff()))
      throw InputError(where + ": the h_stop covariance is not positive semi-definite (a variance would be negative)");
  }
}

const std::vector<std::string> kRequired{"AR", "theta1", "theta1_err", "theta2", "theta2_err",
                                         "A", "A_err", "beta", "beta_err"};
const std::vector<std::string> kOptional{"gamma", "gamma_err", "theta3", "theta3_err"};

flowrule::Calibration readCsvCalibration(const std::filesystem::path& file) {
  // Errors may be inf or NaN where the fit could not constrain a parameter (as calibration.h5
  // holds them): calibration.csv must read back what granflow fit wrote.
  const CsvTable t = readCsv(file, kRequired, kOptional, {"theta1_err", "theta2_err", "A_err", "beta_err", "gamma_err", "theta3_err"});
  std::vector<CalibrationRow> rows;
  auto col = [&](const char* n) { return t.column(n); };
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const auto& v = t.rows[i];
    CalibrationRow r;
    r.AR = v[col("AR")];
    r.theta1Deg = v[col("theta1")]; r.theta1Err = v[col("theta1_err")];
    r.theta2Deg = v[col("theta2")]; r.theta2Err = v[col("theta2_err")];
    r.A = v[col("A")]; r.AErr = v[col("A_err")];
    r.beta = v[col("beta")]; r.betaErr = v[col("beta_err")];
    if (col("gamma") >= 0) r.gamma = v[col("gamma")];
    if (col("gamma_err") >= 0) r.gammaErr = v[col("gamma_err")];
    if (col("theta3") >= 0) r.theta3Deg = v[col("theta3")];
    if (col("theta3_err") >= 0) r.theta3Err = v[col("theta3_err")];
    if (r.theta1Err < 0 || r.theta2Err < 0 || r.AErr < 0 || r.betaErr < 0 || r.gammaErr < 0)
      throw InputError(t.where(i) + ": errors must be >= 0");
    checkRow(r, t.where(i));
    try {
      (void)flowrule::Calibration({r}, std::nullopt, file.string());
    } catch (const flowrule::FlowruleError& e) {
      throw InputError(t.where(i) + ": " + e.what());
    }
    rows.push_back(r);
  }
  try {
    return flowrule::Calibration::withRefittedSigmoid(std::move(rows), file.string());
  } catch (const flowrule::FlowruleError& e) {
    throw InputError(file.string() + ": " + e.what());
  }
}

flowrule::Calibration readH5Calibration(const std::filesystem::path& file) {
  Hdf5Reader h5(file);
  auto col = [&](const std::string& n) { return h5.dataset("/calibration/" + n); };
  const auto ar = col("AR");
  const std::size_t n = ar.size();
  std::vector<std::vector<double>> c;
  for (const auto& name : kRequired) {
    c.push_back(col(name));
    if (c.back().size() != n) throw InputError(file.string() + ": /calibration/" + name + " has the wrong length");
  }
  const bool hasGamma = h5.exists("/calibration/gamma");
  const auto gamma = hasGamma ? col("gamma") : std::vector<double>(n, 0.0);
  const auto gammaErr = h5.exists("/calibration/gamma_err") ? col("gamma_err") : std::vector<double>(n, 0.0);
  const bool hasT3 = h5.exists("/calibration/theta3");
  const auto t3 = hasT3 ? col("theta3") : std::vector<double>();
  const auto t3e = h5.exists("/calibration/theta3_err") ? col("theta3_err") : std::vector<double>(n, 0.0);
  std::vector<unsigned long long> dims;
  std::vector<double> cov;
  if (h5.exists("/calibration/hstop_covariance")) {
    cov = h5.dataset("/calibration/hstop_covariance", &dims);
    if (dims.size() != 3 || dims[0] != n || dims[1] != 3 || dims[2] != 3)
      throw InputError(file.string() + ": /calibration/hstop_covariance must be [n, 3, 3]");
  }
  std::vector<CalibrationRow> rows;
  for (std::size_t i = 0; i < n; ++i) {
    CalibrationRow r;
    r.AR = c[0][i];
    r.theta1Deg = c[1][i]; r.theta1Err = c[2][i];
    r.theta2Deg = c[3][i]; r.theta2Err = c[4][i];
    r.A = c[5][i]; r.AErr = c[6][i];
    r.beta = c[7][i]; r.betaErr = c[8][i];
    r.gamma = gamma[i]; r.gammaErr = gammaErr[i];
    if (hasT3 && std::isfinite(t3[i])) { r.theta3Deg = t3[i]; r.theta3Err = t3e[i]; }
    if (!cov.empty()) {
      Eigen::Matrix3d m;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) m(a, b) = cov[i * 9 + static_cast<std::size_t>(a * 3 + b)];
      r.hstopCovariance = m;
    }
    checkRow(r, file.string() + ": /calibration row " + std::to_string(i + 1));
    rows.push_back(r);
  }
  std::optional<flowrule::BetaSigmoid> sigmoid;
  if (h5.exists("/sigmoid/parameters")) {
    const auto p = h5.dataset("/sigmoid/parameters");
    Eigen::Matrix4d sc = Eigen::Matrix4d::Zero();
    if (h5.exists("/sigmoid/covariance")) {
      const auto v = h5.dataset("/sigmoid/covariance");
      if (v.size() != 16) throw InputError(file.string() + ": /sigmoid/covariance must be [4, 4]");
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) sc(a, b) = v[static_cast<std::size_t>(a * 4 + b)];
    }
    if (p.size() != 4) throw InputError(file.string() + ": /sigmoid/parameters must hold A0, A1, A2, p");
    try {
      sigmoid = flowrule::BetaSigmoid(p[0], p[1], p[2], p[3], sc);
    } catch (const flowrule::FlowruleError& e) {
      throw InputError(file.string() + ": /sigmoid: " + e.what());
    }
  }
  try {
    return flowrule::Calibration(std::move(rows), sigmoid, file.string());
  } catch (const flowrule::FlowruleError& e) {
    throw InputError(file.string() + ": " + e.what());
  }
}

}  // namespace

flowrule::Calibration readCalibration(const std::filesystem::path& file) {
  const auto ext = file.extension().string();
  if (ext == ".h5" || ext == ".hdf5") return readH5Calibration(file);
  return readCsvCalibration(file);
}

std::string calibrationCsv(const flowrule::Calibration& cal, const std::string& comment) {
  bool allT3 = true;
  for (const auto& r : cal.rows()) allT3 = allT3 && r.theta3Deg.has_value();
  std::vector<std::string> cols = kRequired;
  cols.push_back("gamma");
  cols.push_back("gamma_err");
  if (allT3) { cols.push_back("theta3"); cols.push_back("theta3_err"); }
  CsvWriter w(cols);
  if (!comment.empty()) w.comment(comment);
  w.comment("source: " + cal.source());
  w.comment("angles in degrees; *_err are standard errors of the fit (residual-scaled covariance)");
  for (const auto& r : cal.rows()) {
    std::vector<double> v{r.AR, r.theta1Deg, r.theta1Err, r.theta2Deg, r.theta2Err, r.A, r.AErr,
                          r.beta, r.betaErr, r.gamma, r.gammaErr};
    if (allT3) { v.push_back(*r.theta3Deg); v.push_back(r.theta3Err.value_or(0.0)); }
    w.row(v);
  }
  return w.str();
}

std::string sigmoidCsv(const flowrule::BetaSigmoid& s, const std::string& comment) {
  CsvWriter w({"A0", "A0_err", "A1", "A1_err", "A2", "A2_err", "p", "p_err"});
  if (!comment.empty()) w.comment(comment);
  w.comment("paper Eq. 4: beta = A2 + (A1 - A2)/(1 + (AR/A0)^p)");
  const auto& c = s.covariance();
  w.row({s.A0(), std::sqrt(c(0, 0)), s.A1(), std::sqrt(c(1, 1)), s.A2(), std::sqrt(c(2, 2)), s.p(),
         std::sqrt(c(3, 3))});
  return w.str();
}

void writeCalibration(Hdf5Writer& h5, const flowrule::Calibration& cal) {
  const auto& rows = cal.rows();
  auto column = [&](auto get) {
    std::vector<double> v;
    for (const auto& r : rows) v.push_back(get(r));
    return v;
  };
  h5.group("/calibration");
  h5.attribute("/calibration", "source", cal.source());
  h5.attribute("/calibration", "units", "angles in degrees, A dimensionless (h_stop in d), beta and gamma dimensionless");
  h5.dataset("/calibration/AR", column([](const CalibrationRow& r) { return r.AR; }));
  h5.dataset("/calibration/theta1", column([](const CalibrationRow& r) { return r.theta1Deg; }));
  h5.dataset("/calibration/theta1_err", column([](const CalibrationRow& r) { return r.theta1Err; }));
  h5.dataset("/calibration/theta2", column([](const CalibrationRow& r) { return r.theta2Deg; }));
  h5.dataset("/calibration/theta2_err", column([](const CalibrationRow& r) { return r.theta2Err; }));
  h5.dataset("/calibration/A", column([](const CalibrationRow& r) { return r.A; }));
  h5.dataset("/calibration/A_err", column([](const CalibrationRow& r) { return r.AErr; }));
  h5.dataset("/calibration/beta", column([](const CalibrationRow& r) { return r.beta; }));
  h5.dataset("/calibration/beta_err", column([](const CalibrationRow& r) { return r.betaErr; }));
  h5.dataset("/calibration/gamma", column([](const CalibrationRow& r) { return r.gamma; }));
  h5.dataset("/calibration/gamma_err", column([](const CalibrationRow& r) { return r.gammaErr; }));
  h5.dataset("/calibration/theta3", column([](const CalibrationRow& r) { return r.theta3Deg.value_or(NAN); }));
  h5.dataset("/calibration/theta3_err", column([](const CalibrationRow& r) { return r.theta3Err.value_or(NAN); }));
  std::vector<double> cov;
  for (const auto& r : rows) {
    const Eigen::Matrix3d m = r.curve().covariance();
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) cov.push_back(m(a, b));
  }
  h5.dataset("/calibration/hstop_covariance", cov, {rows.size(), 3, 3});
  h5.attribute("/calibration/hstop_covariance", "order", "theta1 [deg], theta2 [deg], A");
  h5.attribute("/calibration/hstop_covariance", "full",
               rows.front().hstopCovariance ? "fitted covariance" : "reconstructed: the published marginal errors with the correlations of an Eq. 1 fit at the row's parameters (docs/physics.md §3)");
  if (cal.sigmoid()) {
    const auto& s = *cal.sigmoid();
    h5.dataset("/sigmoid/parameters", {s.A0(), s.A1(), s.A2(), s.p()});
    h5.attribute("/sigmoid/parameters", "order", "A0, A1, A2, p (paper Eq. 4)");
    std::vector<double> c;
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) c.push_back(s.covariance()(a, b));
    h5.dataset("/sigmoid/covariance", c, {4, 4});
  }
}

SceneCalibration calibrationFromScene(const Scene& scene) {
  SceneCalibration out;
  const std::string& source = scene.text("calibration", "source");
  if (source == "embedded") {
    out.calibration = std::shared_ptr<const flowrule::Calibration>(&flowrule::embeddedCalibration(),
                                                                   [](const flowrule::Calibration*) {});
  } else {
    try {
      out.calibration = std::make_shared<flowrule::Calibration>(readCalibration(source));
    } catch (const InputError& e) {
      scene.fail("calibration", "source", e.what());
    }
  }
  const std::string& bs = scene.text("calibration", "beta_source");
  out.options.betaSource = bs == "sigmoid" ? flowrule::BetaSource::Sigmoid
                           : bs == "rows"  ? flowrule::BetaSource::Rows
                                           : flowrule::BetaSource::Auto;
  if (out.options.betaSource == flowrule::BetaSource::Sigmoid && !out.calibration->sigmoid())
    scene.fail("calibration", "beta_source",
               "\"sigmoid\" needs a calibration with >= 5 AR rows; this one has " +
                   std::to_string(out.calibration->rows().size()));
  out.options.extrapolate = scene.flag("calibration", "extrapolate");
  out.options.theta3OffsetDeg = scene.real("calibration", "theta3_offset_deg");
  out.options.gammaOverride = scene.optionalReal("calibration", "gamma");
  return out;
}

flowrule::FrictionLawSpec frictionSpecFromScene(const Scene& scene, const SceneCalibration& cal, double gravity) {
  flowrule::FrictionLawSpec spec;
  spec.kind = flowrule::parseFrictionLawKind(scene.text("material", "law"));
  spec.mu = scene.real("material", "mu");
  spec.xi = scene.real("material", "xi");
  spec.AR = scene.real("material", "ar");
  spec.kappa = scene.real("material", "kappa");
  spec.gravity = gravity;
  spec.flowRule = cal.options;
  return spec;
}

std::unique_ptr<flowrule::FrictionLaw> frictionLawFromScene(const Scene& scene, const SceneCalibration& cal,
                                                            double gravity) {
  const flowrule::FrictionLawSpec spec = frictionSpecFromScene(scene, cal, gravity);
  try {
    return flowrule::makeFrictionLaw(spec, *cal.calibration);
  } catch (const flowrule::FlowruleError& e) {
    scene.fail("material", spec.kind == flowrule::FrictionLawKind::Coulomb ||
                                   spec.kind == flowrule::FrictionLawKind::Voellmy
                               ? "mu" : "ar",
               e.what());
  }
}

}  // namespace granflow::app
