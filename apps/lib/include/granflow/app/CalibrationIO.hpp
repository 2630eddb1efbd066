#pragma once
// Calibration files: calibration.csv (per-AR rows with marginal errors), sigmoid.csv and
// calibration.h5 (everything, covariances included). Layout in docs/data-contracts.md.
#include <filesystem>
#include <memory>
#include <string>

#include "granflow/flowrule/CampaignFit.hpp"
#include "granflow/flowrule/Calibration.hpp"
#include "granflow/flowrule/FrictionLaw.hpp"

namespace granflow::app {

class Hdf5Writer;
class Scene;

/// Reads calibration.csv (columns AR,theta1,theta1_err,theta2,theta2_err,A,A_err,beta,beta_err
/// [,gamma,gamma_err][,theta3,theta3_err]; the sigmoid is refitted to beta where >= 5 rows,
/// as `granflow fit` does) or calibration.h5 (with covariances and the stored sigmoid).
flowrule::Calibration readCalibration(const std::filesystem::path& file);

std::string calibrationCsv(const flowrule::Calibration& calibration, const std::string& comment);
std::string sigmoidCsv(const flowrule::BetaSigmoid& sigmoid, const std::string& comment);
/// /calibration/* per-AR columns and hstop_covariance [n,3,3]; /sigmoid/{parameters,covariance}.
void writeCalibration(Hdf5Writer& h5, const flowrule::Calibration& calibration);

/// The calibration and evaluation options a scene's [calibration] section names.
struct SceneCalibration {
  std::shared_ptr<const flowrule::Calibration> calibration;
  flowrule::FlowRuleOptions options;
};
SceneCalibration calibrationFromScene(const Scene& scene);

/// The friction-law parameters of a scene's [material] section (AR included).
flowrule::FrictionLawSpec frictionSpecFromScene(const Scene& scene, const SceneCalibration& calibration,
                                                double gravity = 9.81);

/// The friction law of a scene's [material] section (needs [calibration] loaded too).
/// FlowruleErrors (e.g. AR outside the calibrated range) become InputErrors at the key.
std::unique_ptr<flowrule::FrictionLaw> frictionLawFromScene(const Scene& scene,
                                                            const SceneCalibration& calibration,
                                                            double gravity = 9.81);

}  // namespace granflow::app
