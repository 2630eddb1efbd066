#include "granflow/app/ContractTables.hpp"
#include "granflow/app/RunRecord.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "granflow/app/CsvTable.hpp"
#include "granflow/app/Hdf5File.hpp"
#include "granflow/app/InputError.hpp"

namespace granflow::app {
namespace {

// Bounds of a plausible DEM table row (d, sqrt(g d)).
constexpr double kMaxLength = 1e4, kMaxSpeed = 1e4;

bool isHdf5(const std::filesystem::path& f) {
  const auto e = f.extension().string();
  return e == ".h5" || e == ".hdf5";
}

// Column-wise view of either format: name -> values, plus a location per row.
struct Columns {
  std::vector<std::string> names;
  std::vector<std::vector<double>> values;
  std::vector<std::string> where;
  bool synthetic = false;  ///< a comment starts "SYNTHETIC", granflow synth's mark
  bool has(const std::string& n) const { return std::find(names.begin(), names.end(), n) != names.end(); }
  const std::vector<double>& get(const std::string& n) const {
    return values[static_cast<std::size_t>(std::find(names.begin(), names.end(), n) - names.begin())];
  }
};

Columns readColumns(const std::filesystem::path& file, const std::string& group,
                    const std::vector<std::string>& required, const std::vector<std::string>& optional) {
  Columns c;
  if (isHdf5(file)) {
    Hdf5Reader h5(file);
    std::size_t n = 0;
    bool first = true;
    std::vector<std::string> all = required;
    all.insert(all.end(), optional.begin(), optional.end());
    // As an extra CSV column is refused, so is an extra dataset: a misnamed column must not be ignored.
    const std::string prefix = "/" + group + "/";
    for (const auto& o : h5.objects())
      if (o.path.rfind(prefix, 0) == 0 && std::find(all.begin(), all.end(), o.path.substr(prefix.size())) == all.end()) {
        std::string allowed;
        for (const auto& a : all) allowed += (allowed.empty() ? "" : ",") + a;
        throw InputError(file.string() + ": unknown " + (o.dataset ? "dataset " : "object ") + o.path + " (allowed in " + prefix + ": " +
                         allowed + ")");
      }
    for (const auto& name : all) {
      const std::string path = "/" + group + "/" + name;
      const bool req = std::find(required.begin(), required.end(), name) != required.end();
      if (!h5.exists(path)) {
        if (req) throw InputError(file.string() + ": missing dataset " + path);
        continue;
      }
      auto v = h5.dataset(path);
      if (first) { n = v.size(); first = false; }
      if (v.size() != n)
        throw InputError(file.string() + ": " + path + " has " + std::to_string(v.size()) +
                         " values, /" + group + "/" + required.front() + " has " + std::to_string(n));
      for (std::size_t i = 0; i < v.size(); ++i)
        if (!std::isfinite(v[i]))
          throw InputError(file.string() + ":" + path + "[" + std::to_string(i) + "]: value is not finite");
      c.names.push_back(name);
      c.values.push_back(std::move(v));
    }
    if (n == 0) throw InputError(file.string() + ": /" + group + " has no rows");
    for (std::size_t i = 0; i < n; ++i) c.where.push_back(file.string() + ":/" + group + "[" + std::to_string(i) + "]");
  } else {
    const CsvTable t = readCsv(file, required, optional);
    for (const auto& line : t.comments) c.synthetic = c.synthetic || line.rfind("SYNTHETIC", 0) == 0;
    c.names = t.columns;
    c.values.assign(t.columns.size(), {});
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      for (std::size_t j = 0; j < t.columns.size(); ++j) c.values[j].push_back(t.rows[r][j]);
      c.where.push_back(t.where(r));
    }
  }
  return c;
}

void check(bool ok, const std::string& where, const std::string& what) {
  if (!ok) throw InputError(where + ": " + what);
}

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void checkAR(double ar, const std::string& where) {
  check(ar >= 1.0 && ar <= 10.0, where, "AR = " + num(ar) + " is out of range (allowed: [1, 10])");
}

void checkTheta(double t, const std::string& where, const char* col) {
  check(t > 0.0 && t < 90.0, where, std::string(col) + " = " + num(t) + " is out of range (allowed: (0, 90) degrees)");
}

}  // namespace

SteadyTable readSteadyTable(const std::filesystem::path& file) {
  const Columns c = readColumns(file, "steady", {"AR", "theta_deg", "H", "h", "u"}, {"h_err", "u_err"});
  SteadyTable t;
  t.file = file;
  t.where = c.where;
  t.synthetic = c.synthetic;
  const auto& ar = c.get("AR");
  for (std::size_t i = 0; i < ar.size(); ++i) {
    flowrule::SteadyPoint p;
    p.AR = ar[i];
    p.thetaDeg = c.get("theta_deg")[i];
    p.H = c.get("H")[i];
    p.h = c.get("h")[i];
    p.u = c.get("u")[i];
    if (c.has("h_err")) p.hErr = c.get("h_err")[i];
    if (c.has("u_err")) p.uErr = c.get("u_err")[i];
    const auto& w = c.where[i];
    checkAR(p.AR, w);
    checkTheta(p.thetaDeg, w, "theta_deg");
    // A DEM chute is at most thousands of d thick and flows at most thousands of sqrt(g d):
    // anything beyond is a damaged row, not a flow (and would dominate the fit).
    check(p.H > 0.0 && p.H <= kMaxLength, w, "H = " + num(p.H) + " must be in (0, " + num(kMaxLength) + "] (in d)");
    check(p.h > 0.0 && p.h <= kMaxLength, w, "h = " + num(p.h) + " must be in (0, " + num(kMaxLength) + "] (in d)");
    check(p.u >= 0.0 && p.u <= kMaxSpeed, w, "u = " + num(p.u) + " must be in [0, " + num(kMaxSpeed) + "] (in sqrt(g d))");
    check(p.hErr >= 0.0 && p.hErr <= p.h && p.uErr >= 0.0 && p.uErr <= kMaxSpeed, w,
          "errors must be >= 0, h_err at most h and u_err at most " + num(kMaxSpeed));
    t.points.push_back(p);
  }
  return t;
}

HstopTable readHstopTable(const std::filesystem::path& file) {
  const Columns c = readColumns(file, "hstop", {"AR", "H", "theta_stop_deg"}, {"theta_stop_err"});
  HstopTable t;
  t.file = file;
  t.where = c.where;
  t.synthetic = c.synthetic;
  const auto& ar = c.get("AR");
  for (std::size_t i = 0; i < ar.size(); ++i) {
    flowrule::HstopPoint p;
    p.AR = ar[i];
    p.H = c.get("H")[i];
    p.thetaStopDeg = c.get("theta_stop_deg")[i];
    if (c.has("theta_stop_err")) p.thetaStopErr = c.get("theta_stop_err")[i];
    const auto& w = c.where[i];
    checkAR(p.AR, w);
    check(p.H > 0.0 && p.H <= kMaxLength, w, "H = " + num(p.H) + " must be in (0, " + num(kMaxLength) + "] (in d)");
    checkTheta(p.thetaStopDeg, w, "theta_stop_deg");
    check(p.thetaStopErr >= 0.0 && p.thetaStopErr <= 90.0, w, "theta_stop_err must be in [0, 90] (deg)");
    t.points.push_back(p);
  }
  return t;
}

std::string steadyTableCsv(const std::vector<flowrule::SteadyPoint>& points, const std::string& comment,
                           const RunRecord* record) {
  const bool errs = std::any_of(points.begin(), points.end(),
                                [](const auto& p) { return p.hErr > 0.0 || p.uErr > 0.0; });
  std::vector<std::string> cols{"AR", "theta_deg", "H", "h", "u"};
  if (errs) { cols.push_back("h_err"); cols.push_back("u_err"); }
  CsvWriter w(cols);
  if (record) record->write(w);
  if (!comment.empty()) w.comment(comment);
  w.comment("theta in deg; H (settled thickness) and h (flow thickness) in particle diameters d; u in sqrt(g d); "
            "_err: standard errors");
  for (const auto& p : points) {
    std::vector<double> r{p.AR, p.thetaDeg, p.H, p.h, p.u};
    if (errs) { r.push_back(p.hErr); r.push_back(p.uErr); }
    w.row(r);
  }
  return w.str();
}

std::string hstopTableCsv(const std::vector<flowrule::HstopPoint>& points, const std::string& comment,
                          const RunRecord* record) {
  const bool errs = std::any_of(points.begin(), points.end(), [](const auto& p) { return p.thetaStopErr > 0.0; });
  std::vector<std::string> cols{"AR", "H", "theta_stop_deg"};
  if (errs) cols.push_back("theta_stop_err");
  CsvWriter w(cols);
  if (record) record->write(w);
  if (!comment.empty()) w.comment(comment);
  w.comment("H (layer thickness, taken as h_stop) in particle diameters d; theta_stop in deg; theta_stop_err: half "
            "the final bracket");
  for (const auto& p : points) {
    std::vector<double> r{p.AR, p.H, p.thetaStopDeg};
    if (errs) r.push_back(p.thetaStopErr);
    w.row(r);
  }
  return w.str();
}

void writeSteadyTable(Hdf5Writer& h5, const std::vector<flowrule::SteadyPoint>& points) {
  std::vector<double> ar, th, H, h, u, he, ue;
  for (const auto& p : points) {
    ar.push_back(p.AR); th.push_back(p.thetaDeg); H.push_back(p.H); h.push_back(p.h);
    u.push_back(p.u); he.push_back(p.hErr); ue.push_back(p.uErr);
  }
  h5.dataset("/steady/AR", ar);
  h5.dataset("/steady/theta_deg", th);
  h5.dataset("/steady/H", H);
  h5.dataset("/steady/h", h);
  h5.dataset("/steady/u", u);
  h5.dataset("/steady/h_err", he);
  h5.dataset("/steady/u_err", ue);
}

void writeHstopTable(Hdf5Writer& h5, const std::vector<flowrule::HstopPoint>& points) {
  std::vector<double> ar, H, th, te;
  for (const auto& p : points) {
    ar.push_back(p.AR); H.push_back(p.H); th.push_back(p.thetaStopDeg); te.push_back(p.thetaStopErr);
  }
  h5.dataset("/hstop/AR", ar);
  h5.dataset("/hstop/H", H);
  h5.dataset("/hstop/theta_stop_deg", th);
  h5.dataset("/hstop/theta_stop_err", te);
}

}  // namespace granflow::app
