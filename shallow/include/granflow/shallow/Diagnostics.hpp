#pragma once
// Integral quantities of a state: volume, kinetic energy, front, rear, centroid.
#include "granflow/shallow/ShallowModel.hpp"

namespace granflow::shallow {

struct FlowDiagnostics {
  double volume = 0.0;          ///< sum h ds, m^2 per unit width
  double outflow = 0.0;         ///< volume that left through the boundaries, m^2
  double kineticEnergy = 0.0;   ///< sum h u^2 / 2 ds (per unit density and width), m^4/s^2
  double front = 0.0;           ///< s of the downslope edge of the mass, m
  double rear = 0.0;            ///< s of the upslope edge, m
  double centroid = 0.0;        ///< sum s h / sum h, m
  double maxDepth = 0.0, maxSpeed = 0.0;
  bool allAtRest = false;       ///< q = 0 in every cell
  /// At rest and every face held by friction: nothing will move again (only meaningful for
  /// the integrator's current state, whose faces the model has classified).
  bool staticEquilibrium = false;
  bool empty = true;            ///< no cell above the threshold
};

/// Front and rear: with edgeVolumeFraction f > 0, the positions with a fraction f of the
/// volume beyond them (downslope, resp. upslope), interpolated within the cell; robust to the
/// thin h_stop layer a flow leaves behind. With f = 0, the outer faces of the cells deeper
/// than `threshold` (m).
FlowDiagnostics diagnose(const ShallowModel& model, const double* U, double threshold,
                         double edgeVolumeFraction = 0.0);

}  // namespace granflow::shallow
