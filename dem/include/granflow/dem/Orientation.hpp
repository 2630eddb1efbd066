#pragma once
// Orientation statistics of elongated particles (docs/physics.md §2, paper Eq. 3). The angles
// are of directors (the major axis projected on a plane, sign-free), in (-90, 90] deg:
//   director mean   alpha_avg = 1/2 atan2(<sin 2 alpha>, <cos 2 alpha>)
//                   (an arithmetic mean of directors is wrong near +-90 deg);
//   order parameter S = (3 <cos^2(alpha - alpha_avg)> - 1) / 2,
//                   1 for aligned directors and 0.25 (not 0) for isotropic projected angles;
//   preferred angle alpha_p, the mode of the histogram.
#include <vector>

namespace granflow::dem {

class DemEngine;

/// Folds any angle (deg) into (-90, 90].
double foldDirector(double angleDeg);
/// Director mean (deg) of directors given in degrees.
double directorMean(const std::vector<double>& anglesDeg);
/// Order parameter about the director mean.
double orderParameter(const std::vector<double>& anglesDeg);
/// Histogram of directors on (-90, 90] with `bins` bins, as a probability density (1/deg).
std::vector<double> directorPdf(const std::vector<double>& anglesDeg, int bins);
/// Centre (deg) of the most populated of `bins` bins.
double preferredAngle(const std::vector<double>& anglesDeg, int bins);

/// Projected directors of the rods' major axes, collected over snapshots:
/// alpha_xz = atan(e_z / e_x) in the flow-gradient plane, alpha_xy = atan(e_y / e_x) in the
/// bed plane (deg, folded into (-90, 90]), for rods whose centre lies in [zLow, zHigh].
struct OrientationSample {
  std::vector<double> alphaXz, alphaXy;
  void sample(const DemEngine& engine, double zLow, double zHigh);
};

struct OrientationSummary {
  double meanXz = 0.0, meanXy = 0.0;        ///< director means
  double orderXz = 0.0, orderXy = 0.0;      ///< S about each mean
  double preferredXz = 0.0;                 ///< alpha_xz^p, the mode of the `bins`-bin histogram
  std::vector<double> pdfXz, pdfXy;         ///< on (-90, 90], `bins` bins
  std::size_t count = 0;
};

OrientationSummary summarize(const OrientationSample& s, int bins = 36);

}  // namespace granflow::dem
