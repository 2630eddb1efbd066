#pragma once
// The documented layout of each HDF5 file granflow writes: every dataset with its units and a
// short description. One table serves three jobs: Hdf5Writer attaches `units` and
// `description` to each dataset from it (and refuses a dataset it does not list),
// `granflow layouts` prints it as docs/output-layouts.md, and the tests walk real outputs
// against it both ways.
//
// Attributes cannot carry attributes: an attribute's unit is the suffix of its name (_m, _s,
// _deg, _d, _tau, ...: attributeUnitSuffixes()); the names without one are listed with their
// meaning (unitlessAttributes()).
#include <string>
#include <vector>

namespace granflow::app {

struct DatasetDoc {
  std::string path;         ///< "/a/b"; a segment "*" matches any one name (e.g. /runs/*/deposit_h)
  std::string units;        ///< SI as text ("m", "m/s", "m^2"); "1": dimensionless; "flag": 0 or 1
  std::string description;  ///< one line
  std::string when;         ///< empty: always written; else when it is (e.g. "on a DEM")
  /// Whether `path` is this entry's (segments equal, or "*").
  bool matches(const std::string& path) const;
};

struct FileLayout {
  std::string id;        ///< stored as the file's root attribute `layout`
  std::string file;      ///< file name in the output directory
  std::string commands;  ///< which commands write it
  std::vector<DatasetDoc> datasets;
  /// The entry whose path matches; nullptr if none.
  const DatasetDoc* find(const std::string& path) const;
};

const FileLayout& runoutLayout1D();
const FileLayout& runoutLayout2D();
const FileLayout& compareLayout1D();
const FileLayout& compareLayout2D();
const FileLayout& demLayout();
const FileLayout& steadyLayout();
const FileLayout& hstopLayout();
const FileLayout& calibrationFitLayout();     ///< granflow fit, campaign run
const FileLayout& calibrationReportLayout();  ///< granflow calibration
/// Attributes cannot carry attributes, so an attribute's unit is the suffix of its name; these
/// are the suffixes (without the underscore: "m" for _m, "tau" for _tau).
const std::vector<std::string>& attributeUnitSuffixes();
/// The attribute names without a unit suffix that granflow writes (dimensionless numbers,
/// counts, flags and text), each with its meaning.
struct UnitlessAttribute {
  std::string name, meaning;
};
const std::vector<UnitlessAttribute>& unitlessAttributes();
/// Whether an attribute name follows that convention (a listed suffix or a listed name).
bool attributeNameStatesUnit(const std::string& name);
/// Every layout, in document order.
std::vector<const FileLayout*> outputLayouts();
/// docs/output-layouts.md.
std::string outputLayoutsMarkdown();

}  // namespace granflow::app
