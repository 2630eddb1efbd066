// granflow friction: evaluate mu_b for one (AR, h, Fr) and say which branch of the law is used.
// The options are scene keys ([material], [calibration]) in command-line form, checked by the
// same schema as a scene file.
#include <iomanip>
#include <iostream>
#include <optional>

#include "Commands.hpp"
#include "granflow/app/CalibrationIO.hpp"
#include "granflow/app/InputError.hpp"
#include "granflow/app/Scene.hpp"

namespace granflow::cli {
namespace {

struct FrictionOptions {
  double h = 0.0, froude = 0.0, cosTheta = 1.0, gravity = 9.81;
  std::optional<double> ar, mu, xi, kappa, theta3Offset, gamma;
  std::optional<std::string> law, calibration, betaSource;
  bool extrapolate = false;
};

std::string number(double v) {
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}

int runFriction(const FrictionOptions& o) {
  if (!(o.h > 0.0)) throw app::InputError("--h: thickness must be > 0 (in d)");
  if (!(o.froude >= 0.0)) throw app::InputError("--fr: Froude number must be >= 0");
  if (!(o.cosTheta > 0.0 && o.cosTheta <= 1.0)) throw app::InputError("--cos-theta: must be in (0, 1]");
  std::vector<std::string> set;
  if (o.law) set.push_back("material.law=" + *o.law);
  if (o.ar) set.push_back("material.ar=" + number(*o.ar));
  if (o.mu) set.push_back("material.mu=" + number(*o.mu));
  if (o.xi) set.push_back("material.xi=" + number(*o.xi));
  if (o.kappa) set.push_back("material.kappa=" + number(*o.kappa));
  if (o.calibration) set.push_back("calibration.source=" + *o.calibration);
  if (o.betaSource) set.push_back("calibration.beta_source=" + *o.betaSource);
  if (o.theta3Offset) set.push_back("calibration.theta3_offset_deg=" + number(*o.theta3Offset));
  if (o.gamma) set.push_back("calibration.gamma=" + number(*o.gamma));
  if (o.extrapolate) set.push_back("calibration.extrapolate=true");
  const app::Scene scene = app::Scene::load({}, {"calibration", "material"}, set);
  const auto cal = app::calibrationFromScene(scene);
  const auto law = app::frictionLawFromScene(scene, cal, o.gravity);
  const flowrule::BasalState s{o.h, o.froude, o.cosTheta};
  std::cout << std::setprecision(6) << "law       " << law->describe() << "\n"
            << "h         " << o.h << " d\n"
            << "Fr        " << o.froude << "\n"
            << "mu_b      " << std::setprecision(10) << law->mu(s) << "\n"
            << "branch    " << flowrule::branchName(law->branch(s)) << "\n"
            << "mu_static " << law->muStatic(o.h) << "  (largest friction a layer at rest mobilises)\n";
  return 0;
}

}  // namespace

void addFrictionCommand(CLI::App& app, Runner& run) {
  auto* cmd = app.add_subcommand("friction", "evaluate the basal friction mu_b(h, Fr, AR) and its branch");
  auto o = std::make_shared<FrictionOptions>();
  cmd->add_option("--h", o->h, "flow thickness [d]")->required()->check(CLI::Range(1e-9, 1e9));
  cmd->add_option("--fr", o->froude, "Froude number |u|/sqrt(g h) [-]")->required()->check(CLI::Range(0.0, 1e6));
  cmd->add_option("--ar", o->ar, "particle aspect ratio [-] (default 1.0)");
  cmd->add_option("--law", o->law, "coulomb | voellmy | eq7 | pouliquen_forterre (default)");
  cmd->add_option("--calibration", o->calibration,
                  "calibration.csv or calibration.h5 from `granflow fit` (default: embedded Table 2)");
  cmd->add_option("--beta-source", o->betaSource, "auto | sigmoid | rows");
  cmd->add_option("--mu", o->mu, "Coulomb/Voellmy friction coefficient [-] (default 0.4)");
  cmd->add_option("--xi", o->xi, "Voellmy turbulence coefficient [m/s^2] (default 1000)");
  cmd->add_option("--kappa", o->kappa, "P&F intermediate-branch exponent [-] (default 1e-3)");
  cmd->add_option("--theta3-offset", o->theta3Offset, "theta3 - theta1 where the calibration has none [deg] (default 1.2)");
  cmd->add_option("--gamma", o->gamma, "override the Fr intercept gamma [-]");
  cmd->add_option("--cos-theta", o->cosTheta, "cosine of the slope (Voellmy only) [-] (default 1)");
  cmd->add_option("--gravity", o->gravity, "gravity for Voellmy [m/s^2] (default 9.81)");
  cmd->add_flag("--extrapolate", o->extrapolate, "allow AR outside the calibrated range");
  cmd->callback([&run, o] { run = [o] { return runFriction(*o); }; });
}

}  // namespace granflow::cli
