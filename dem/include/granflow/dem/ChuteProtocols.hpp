#pragma once
// The measurements the paper makes on a chute (docs/physics.md §2), as pure computations with a
// progress hook:
//   pluviate   rain the column onto the base at theta = 0 until it is at rest; H = 2<z>.
//   runHstop   for one H: from the settled bed, accelerate (16 tau at 60 deg), drop to theta,
//              classify: stopped when the mean velocity over a window is below a threshold,
//              flowing when it is above 10x the threshold and no longer falls (or is above the threshold at the longest
//              observation, flagged as still decelerating); bisect theta; theta_stop is the mean of the largest
//              stopping and the smallest flowing angle, its error half their distance.
//   runSteady  for one (theta, H): run until the steady-state test holds for u and h over a
//              trailing window (SteadyStateTest.hpp), then time-average u and h with
//              block-averaged errors and, if asked, the layer profiles. A run that stops or
//              never settles within the maximum time is reported as such and never averaged.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "granflow/dem/BlockAverage.hpp"
#include "granflow/dem/Chute.hpp"
#include "granflow/dem/DemEngine.hpp"
#include "granflow/dem/LayerProfiles.hpp"
#include "granflow/dem/Orientation.hpp"

namespace granflow::dem {

/// What a protocol reports now and then (after each sample chunk): the phase, its simulated
/// time and planned end (tau), and the layer's state.
struct PhaseReport {
  const std::string& phase;
  double t = 0.0, tEnd = 0.0;  ///< tau since the phase began; its planned length
  double u = 0.0;              ///< mean velocity along the slope of the flowing particles, sqrt(g d)
  double h = 0.0;              ///< layer thickness 2<z>, d
  double kePerParticle = 0.0;  ///< m g d
};
using ProgressHook = std::function<void(const PhaseReport&)>;

/// Stopped: the mean velocity along the slope, averaged over a window, is below this
/// (sqrt(g d); a flow near its stopping angle moves at 0.1-0.5, a bed at rest creeps at
/// < 1e-4 while its particles may still rattle, so kinetic energy is the worse criterion).
inline constexpr double kDefaultStoppedU = 5e-3;

/// The one rest test of every protocol's pluviation (granflow dem, hstop, steady and the
/// campaign): the kinetic energy per flowing particle is below this (m g d) at three checks
/// 0.5 tau apart in a row.
inline constexpr double kRestKePerParticle = 1e-6;
inline constexpr double kRestCheckTau = 0.5;
inline constexpr int kRestChecks = 3;

struct SettledBed {
  Particles particles;  ///< in the chute's order (an engine renumbers its spheres; the bed does not keep that)
  std::optional<Bodies> bodies;  ///< rods only
  double H = 0.0;        ///< measured 2<z>, d
  double tau = 0.0;      ///< settling time used
  bool atRest = false;   ///< KE per particle fell below restKe before maxTau
};

/// Pluviation at theta = 0 from the chute's loose column; at rest when KE per flowing particle
/// stays below restKe for kRestChecks checks kRestCheckTau apart (every protocol uses the
/// default; the DEM bench keeps its own looser threshold for its fixed yardstick state).
SettledBed pluviate(const Chute& chute, const DemSettings& settings, double maxTau, double restKe = kRestKePerParticle,
                    const ProgressHook& hook = {});

struct HstopSpec {
  double accelerateAngleDeg = 60.0, accelerateTau = 16.0;
  double thetaLowDeg = 18.0, thetaHighDeg = 30.0;  ///< the bracket: low must stop, high must flow
  double resolutionDeg = 0.25;                      ///< bisect until high - low <= this
  double observeTau = 200.0;                        ///< longest time at theta before classifying
  double windowTau = 10.0;                          ///< mean velocity averaged over the last window
  double stoppedU = kDefaultStoppedU;
  /// Flowing once the mean velocity's fitted change over the last window is above -this * its mean
  /// (steady or accelerating), after at least two windows.
  double decelerationTolerance = 0.05;
  /// Creeping, so not a sustained flow: after two windows the window's Froude number u / sqrt(g h)
  /// is below this (0: no creep test). A steady flow of Pouliquen's rule has Fr = beta h/h_stop
  /// >= beta (0.22 at AR 1, more for rods); a layer near h_stop may creep at a third of that for
  /// a thousand tau and then stop (docs/validation/hstop_protocol).
  double creepFroude = 0.0;
};

/// What the h_stop rule says of a trial so far.
enum class TrialVerdict { Undecided, Stopped, Creeping, Flowing };

/// The h_stop rule on a trial's series at theta (t since the drop to theta, tau; u the mean
/// velocity along the slope, sqrt(g d)) with the layer's thickness h (d), in this order:
/// stopped when the window's mean u is below stoppedU; after two windows, creeping when its
/// Froude number is below creepFroude, flowing when its u is above 10 stoppedU and its
/// least-squares change over the window is above -decelerationTolerance times its mean.
TrialVerdict classifyTrial(const std::vector<double>& t, const std::vector<double>& u, double h, const HstopSpec& spec);

/// The mean of v over the samples of the last window (t[k] >= t.back() - window); 0 when empty.
double trailingMean(const std::vector<double>& t, const std::vector<double>& v, double window);

struct HstopTrial {
  double thetaDeg = 0.0;
  bool flowing = false;
  bool stillDecelerating = false;  ///< classified flowing at observeTau while still slowing down
  bool creeping = false;           ///< not flowing: moving, but below HstopSpec::creepFroude
  double kePerParticle = 0.0;  ///< window mean at the decision (m g d)
  double uWindow = 0.0;        ///< window mean of the mean velocity at the decision
  double u = 0.0, h = 0.0;     ///< at the decision
  double tau = 0.0;            ///< time spent at theta
};

struct HstopResult {
  double H = 0.0;
  double thetaStopDeg = 0.0, thetaStopErr = 0.0;
  double largestStoppingDeg = 0.0, smallestFlowingDeg = 0.0;
  bool bracketed = false;  ///< the low end stopped and the high end flowed
  std::vector<HstopTrial> trials;
  long steps = 0;
  double wallSeconds = 0.0;  ///< of the whole bisection, processes before a resume included
};

HstopResult runHstop(const Chute& chute, const SettledBed& bed, const DemSettings& settings, const HstopSpec& spec,
                     const ProgressHook& hook = {});

/// One decision of the h_stop protocol: from the settled bed, accelerate, then theta.
HstopTrial classifyAt(const Chute& chute, const SettledBed& bed, const DemSettings& settings, const HstopSpec& spec,
                      double thetaDeg, long* steps, const ProgressHook& hook = {});

/// Where an h_stop bisection is: the finished trials and, when one is under way, its phase,
/// step in phase and series (its engine state is kept beside this, e.g. in a checkpoint).
struct HstopProgress {
  std::vector<HstopTrial> trials;  ///< finished, in the order they ran
  long steps = 0;                  ///< engine steps of the finished trials
  double wallSeconds = 0.0;        ///< wall time so far, this process and the ones before it
  bool underway = false;           ///< a trial has begun and not ended
  double thetaDeg = 0.0;           ///< its angle
  int phase = 0;                   ///< 0 acceleration, 1 at theta
  long stepInPhase = 0;
  double t0 = 0.0;                 ///< engine time when theta began
  std::vector<double> t, u, ke;    ///< its samples at theta
};

/// The angle of the next trial after `trials` (low end, high end, then midpoints of the bracket),
/// or none when the bisection is over or the ends do not bracket.
std::optional<double> nextHstopTheta(const HstopSpec& spec, const std::vector<HstopTrial>& trials);

/// The gravity of the trial under way's phase (the acceleration angle, then its theta): an
/// engine built with it on the trial's saved state continues it bit for bit.
std::array<double, 3> hstopGravity(const HstopSpec& spec, const HstopProgress& progress);

/// Called after every sample of a trial with its engine, and after every finished trial with
/// none (the progress then has underway = false); it may throw to abandon the run.
using HstopSampleHook = std::function<void(const DemEngine* engine, const HstopProgress& progress)>;

/// Runs (or continues) the bisection from `progress`; `underwayState` is the engine state of the
/// trial under way (required when progress.underway). A continued run gives the uninterrupted
/// one's trials bit for bit.
HstopResult runHstop(const Chute& chute, const SettledBed& bed, const DemSettings& settings, const HstopSpec& spec,
                     HstopProgress progress, const std::optional<EngineState>& underwayState, const ProgressHook& hook = {},
                     const HstopSampleHook& onSample = {});

struct ProfileSpec {
  double layerD = 2.0;        ///< layer thickness
  double excludeD = 2.0;      ///< excluded near the base and the free surface in summaries
  double intervalTau = 0.5;   ///< time between profile snapshots
};

struct SteadySpec {
  double thetaDeg = 25.0;
  bool accelerate = false;        ///< first accelerate like the h_stop protocol (a quicker start)
  double accelerateAngleDeg = 60.0, accelerateTau = 16.0;
  double maxTau = 600.0;          ///< give up (not steady) after this long at theta
  double sampleIntervalTau = 0.5;
  double trendWindowTau = 100.0;  ///< the steady-state test's trailing window
  double tolerance = 0.02;        ///< allowed relative change of u and h over the window
  double averageTau = 100.0;      ///< averaging window once steady
  double stoppedU = kDefaultStoppedU;
  std::optional<ProfileSpec> profiles;  ///< layer profiles, computed only when asked
  /// Rods: orientation statistics outside the excluded zones, computed only when asked (sampled
  /// at observation.intervalTau, excluding observation.excludeD; the profiles' values when both).
  bool orientation = false;
  ProfileSpec observation;  ///< sampling of the orientation statistics
};

/// Standard error of the time average against the averaged simulated time and its wall cost.
struct ErrorPoint {
  double averagedTau = 0.0, wallSeconds = 0.0;
  double u = 0.0, uErr = 0.0, h = 0.0, hErr = 0.0;
};

enum class SteadyStatus { Steady, Stopped, NotSteady };

struct SteadyResult {
  SteadyStatus status = SteadyStatus::NotSteady;
  double tSteady = 0.0;            ///< time at theta when the test first held
  double averageStart = 0.0, averageEnd = 0.0;
  BlockEstimate u, h;
  double froude = 0.0, froudeErr = 0.0;  ///< u / sqrt(g h) (errors combined as independent)
  double uChangeInWindow = 0.0;          ///< relative fitted change of u over the averaging window
  std::vector<double> t, useries, hseries, ke;  ///< the whole run at theta (and acceleration, t < 0)
  std::vector<ErrorPoint> errorVsTime;
  std::optional<LayerProfile> profile;
  std::optional<OrientationSummary> orientation;  ///< rods, when asked: over the averaging window, outside the excluded zones
  long steps = 0;
  double wallSeconds = 0.0;
};

SteadyResult runSteady(const Chute& chute, const SettledBed& bed, const DemSettings& settings, const SteadySpec& spec,
                       const ProgressHook& hook = {});

enum class SteadyPhase { Acceleration = 0, Approach = 1, Average = 2 };

/// Where a steady run is, beyond its engine: with the engine's state, enough to continue it
/// bit for bit (a checkpoint holds both). A fresh run starts from startSteady().
struct SteadyProgress {
  SteadyPhase phase = SteadyPhase::Approach;
  long stepInPhase = 0;       ///< steps done in the current phase
  double settledH = 0.0;      ///< H = 2<z> of the settled bed the run started from
  long stepsAtStart = 0;      ///< engine steps when the protocol began (a warm start carries earlier ones)
  long settleSteps = 0;       ///< steps of the pluviation this run paid for (0 for a warm start): its cost, not its series
  double t0 = 0.0;            ///< engine time when the run at theta began
  std::size_t firstAtTheta = 0;   ///< index of the first sample at theta in the series
  std::size_t firstAveraged = 0;  ///< index of the first sample of the averaging window
  double wallSeconds = 0.0;   ///< wall time spent so far, by this process and the ones before it
  double wallAtSteady = 0.0;  ///< wallSeconds when the averaging began
  int nextErrorMark = 1;      ///< next of the 8 error-against-time marks in the window
  long observations = 0;      ///< samples in the window so far (profiles/orientation every few)
  SteadyResult result;        ///< series, status, tSteady, averageStart and error marks so far
  double profileTop = 0.0;    ///< top of the profile layers (fixed when the averaging began)
  std::vector<double> profileSums;  ///< LayerProfiles::sums() so far
  OrientationSample orientations;
};

/// The progress of a run that has not begun: its first phase (acceleration if the spec asks for
/// one), the settled H, and the engine's step count at the start.
SteadyProgress startSteady(const SteadySpec& spec, double settledH, long engineSteps);

/// The gravity of the progress's phase: an engine built for runSteady with it starts bit for bit
/// where the run left off (setting another one shifts the last forces by round-off).
std::array<double, 3> steadyGravity(const SteadySpec& spec, const SteadyProgress& progress);

/// Called after every time-series sample with the engine and the progress so far (e.g. to write
/// a checkpoint); it may throw to abandon the run.
using SteadySampleHook = std::function<void(const DemEngine& engine, const SteadyProgress& progress)>;

/// Runs (or continues) the steady protocol on `engine` from `progress`; the engine's gravity is
/// set for the current phase. A run continued from a saved (state, progress) pair gives the
/// same result, bit for bit, as one never interrupted (apart from wall times).
SteadyResult runSteady(const Chute& chute, DemEngine& engine, const SteadySpec& spec, SteadyProgress progress,
                       const ProgressHook& hook = {}, const SteadySampleHook& onSample = {});
/// The same, continuing `progress` in place: when it returns, `progress` is where the run ended
/// (with the engine's state, a warm start for a neighbouring run, or a final checkpoint).
SteadyResult continueSteady(const Chute& chute, DemEngine& engine, const SteadySpec& spec, SteadyProgress& progress,
                            const ProgressHook& hook = {}, const SteadySampleHook& onSample = {});

}  // namespace granflow::dem
