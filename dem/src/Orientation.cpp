#include "granflow/dem/Orientation.hpp"

#include "granflow/dem/DemEngine.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace granflow::dem {
namespace {
constexpr double kRad = std::numbers::pi / 180.0;
}

double foldDirector(double a) {
  a = std::fmod(a, 180.0);
  if (a > 90.0) a -= 180.0;
  if (a <= -90.0) a += 180.0;
  return a;
}

double directorMean(const std::vector<double>& angles) {
  double s = 0.0, c = 0.0;
  for (double a : angles) {
    s += std::sin(2.0 * a * kRad);
    c += std::cos(2.0 * a * kRad);
  }
  return foldDirector(0.5 * std::atan2(s, c) / kRad);
}

double orderParameter(const std::vector<double>& angles) {
  if (angles.empty()) return 0.0;
  const double mean = directorMean(angles);
  double c2 = 0.0;
  for (double a : angles) {
    const double c = std::cos((a - mean) * kRad);
    c2 += c * c;
  }
  return 0.5 * (3.0 * c2 / static_cast<double>(angles.size()) - 1.0);
}

std::vector<double> directorPdf(const std::vector<double>& angles, int bins) {
  std::vector<double> pdf(static_cast<std::size_t>(std::max(1, bins)), 0.0);
  if (angles.empty()) return pdf;
  const double width = 180.0 / static_cast<double>(pdf.size());
  for (double a : angles) {
    const double u = (foldDirector(a) + 90.0) / width;  // (0, bins]
    const auto k = static_cast<std::size_t>(std::clamp(std::ceil(u) - 1.0, 0.0, static_cast<double>(pdf.size() - 1)));
    pdf[k] += 1.0;
  }
  for (double& v : pdf) v /= static_cast<double>(angles.size()) * width;
  return pdf;
}

double preferredAngle(const std::vector<double>& angles, int bins) {
  const auto pdf = directorPdf(angles, bins);
  const auto k = static_cast<double>(std::max_element(pdf.begin(), pdf.end()) - pdf.begin());
  const double width = 180.0 / static_cast<double>(pdf.size());
  return -90.0 + (k + 0.5) * width;
}

void OrientationSample::sample(const DemEngine& engine, double zLow, double zHigh) {
  const Bodies* b = engine.bodies();
  if (!b) return;
  for (std::size_t k = 0; k < b->size(); ++k) {
    if (b->z[k] < zLow || b->z[k] > zHigh) continue;
    const Vector3 e = rotateToSpace(b->q[k], {1.0, 0.0, 0.0});
    // atan2 of the projection, folded: a director has no sign.
    alphaXz.push_back(foldDirector(std::atan2(e[2], e[0]) / kRad));
    alphaXy.push_back(foldDirector(std::atan2(e[1], e[0]) / kRad));
  }
}

OrientationSummary summarize(const OrientationSample& s, int bins) {
  OrientationSummary r;
  r.count = s.alphaXz.size();
  if (r.count == 0) return r;
  r.meanXz = directorMean(s.alphaXz);
  r.meanXy = directorMean(s.alphaXy);
  r.orderXz = orderParameter(s.alphaXz);
  r.orderXy = orderParameter(s.alphaXy);
  r.preferredXz = preferredAngle(s.alphaXz, bins);
  r.pdfXz = directorPdf(s.alphaXz, bins);
  r.pdfXy = directorPdf(s.alphaXy, bins);
  return r;
}

}  // namespace granflow::dem
