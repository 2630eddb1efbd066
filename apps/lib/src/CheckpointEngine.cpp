#include "granflow/app/CheckpointEngine.hpp"

#include <stdlib.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "granflow/app/DemCheckpoint.hpp"
#include "granflow/app/DemScene.hpp"
#include "granflow/app/HstopCheckpoint.hpp"
#include "granflow/app/InputError.hpp"
#include "granflow/app/Scene.hpp"
#include "granflow/app/SteadyCheckpoint.hpp"
#include "granflow/dem/ChuteProtocols.hpp"
#include "granflow/dem/ChuteRun.hpp"

namespace granflow::app {
namespace {

namespace fs = std::filesystem;

/// The scene a checkpoint records, read as its command read it. Scene reads files, so the text
/// goes through a temporary one; its name in a message is replaced by the checkpoint's.
Scene recordedScene(const CheckpointFile& c) {
  std::string name = (fs::temp_directory_path() / "granflow-scene-XXXXXX").string();
  const int fd = ::mkstemp(name.data());
  if (fd < 0) throw InputError("cannot create a temporary file for the scene recorded in " + c.file.string());
  ::close(fd);
  struct Remove {
    std::string path;
    ~Remove() { std::error_code ignored; fs::remove(path, ignored); }
  } remove{name};
  std::ofstream(name) << c.scene;
  try {
    return Scene::load(name, {"chute", "contact", "hstop", "steady", "observables", "output"}, {});
  } catch (const InputError& e) {
    std::string what = e.what();
    for (std::size_t at; (at = what.find(name)) != std::string::npos;)
      what.replace(at, name.size(), "the scene recorded in " + c.file.string());
    throw InputError(what);
  }
}

std::string degrees(double theta) {
  std::ostringstream s;
  s << theta << " deg";
  return s.str();
}

}  // namespace

CheckpointEngine continueCheckpoint(const fs::path& path) {
  std::ostringstream skipped;
  CheckpointFile c;
  try {
    c = openCheckpointOrNewest(path, skipped);
  } catch (const InputError& e) {
    throw InputError(e.what() + (skipped.str().empty() ? "" : "\n" + skipped.str()));
  }
  const Scene scene = recordedScene(c);
  CheckpointEngine out;
  out.file = c.file;
  out.protocol = c.protocol;
  out.settledH = c.settledH;
  out.chute = dem::buildChute(chuteSpecFromScene(scene));
  dem::DemSettings settings = checkedSettings(scene, out.chute);
  dem::EngineState state;
  if (c.protocol == "steady") {
    SteadyCheckpoint s = readSteadyCheckpoint(c.file);
    const dem::SteadySpec spec = steadySpecFromScene(scene);
    settings.gravity = dem::steadyGravity(spec, s.progress);
    const bool accelerating = s.progress.phase == dem::SteadyPhase::Acceleration;
    out.thetaDeg = accelerating ? spec.accelerateAngleDeg : spec.thetaDeg;
    out.where = std::string("steady run: ") +
                (accelerating ? "acceleration" : s.progress.phase == dem::SteadyPhase::Approach ? "approach" : "averaging") +
                " at " + degrees(out.thetaDeg);
    state = std::move(s.state);
  } else if (c.protocol == "hstop") {
    HstopCheckpoint h = readHstopCheckpoint(c.file);
    if (!h.progress.underway || !h.underway)
      throw InputError(c.file.string() + ": an h_stop checkpoint between trials holds only the settled bed at rest; "
                       "a state to continue needs a trial under way (an earlier or later checkpoint of the run)");
    const dem::HstopSpec spec = hstopSpecFromScene(scene);
    settings.gravity = dem::hstopGravity(spec, h.progress);
    out.thetaDeg = h.progress.phase == 0 ? spec.accelerateAngleDeg : h.progress.thetaDeg;
    out.where = "h_stop trial at " + degrees(h.progress.thetaDeg) +
                (h.progress.phase == 0 ? ": acceleration at " + degrees(out.thetaDeg) : std::string(": at its angle"));
    state = std::move(*h.underway);
  } else {
    DemCheckpoint d = readDemCheckpoint(c.file);
    const dem::ChuteRunSpec spec = chuteRunSpecFromScene(scene);
    settings.gravity = dem::chuteGravity(spec, d.progress.chute.phase);
    const dem::ChutePhase phase = d.progress.chute.phase;
    out.thetaDeg = phase == dem::ChutePhase::Pluviation ? 0.0 : phase == dem::ChutePhase::Acceleration ? spec.accelerateAngleDeg : spec.thetaDeg;
    out.where = std::string("dem run: ") + dem::chutePhaseName(phase) + " at " + degrees(out.thetaDeg);
    state = std::move(d.state);
  }
  // The scene is the checkpoint's own, so a mismatch means a damaged file.
  const auto& q = out.chute.particles;
  if (state.particles.size() != q.size() || state.bodies.has_value() != out.chute.bodies.has_value() ||
      (state.bodies && state.bodies->size() != out.chute.bodies->size()))
    throw InputError(c.file.string() + ": its state has " + std::to_string(state.particles.size()) +
                     " spheres, the chute of the scene it records " + std::to_string(q.size()) + " (damaged?)");
  out.engine = std::make_unique<dem::DemEngine>(state, settings);
  return out;
}

}  // namespace granflow::app
