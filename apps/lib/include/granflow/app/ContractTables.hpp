#pragma once
// The data contracts between DEM campaigns (ours or LAMMPS/LIGGGHTS/MercuryDPM) and the fit.
// Documented in docs/data-contracts.md.
//
// Steady-flow table: AR, theta_deg, H, h, u [, h_err, u_err]   (lengths in d, u in sqrt(g d))
// h_stop table:      AR, H, theta_stop_deg [, theta_stop_err]
// as CSV (header line, '#' comments) or as HDF5 (groups /steady and /hstop, one 1-D dataset
// per column, same names).
#include <filesystem>
#include <string>
#include <vector>

#include "granflow/flowrule/FroudeLaw.hpp"
#include "granflow/flowrule/HstopCurve.hpp"

namespace granflow::app {

class RunRecord;

class Hdf5Writer;

struct SteadyTable {
  std::filesystem::path file;
  std::vector<flowrule::SteadyPoint> points;
  std::vector<std::string> where;  ///< "file:line" (or "file:/steady[i]") of each point
  bool synthetic = false;          ///< a '#' comment says SYNTHETIC (granflow synth): not DEM data
};

struct HstopTable {
  std::filesystem::path file;
  std::vector<flowrule::HstopPoint> points;
  std::vector<std::string> where;
  bool synthetic = false;  ///< as SteadyTable's
};

/// Reads and checks a table (.csv, or .h5/.hdf5). Throws InputError naming file, line and
/// reason for a missing column, a NaN, H <= 0, theta outside (0, 90), AR < 1, a negative error.
SteadyTable readSteadyTable(const std::filesystem::path& file);
HstopTable readHstopTable(const std::filesystem::path& file);

/// CSV text of the tables (header + rows), optional columns included when any row has them,
/// after the run's provenance (when a record is given), the comment and the units.
std::string steadyTableCsv(const std::vector<flowrule::SteadyPoint>& points, const std::string& comment,
                           const RunRecord* record = nullptr);
std::string hstopTableCsv(const std::vector<flowrule::HstopPoint>& points, const std::string& comment,
                          const RunRecord* record = nullptr);
/// The same into an HDF5 file, under /steady or /hstop.
void writeSteadyTable(Hdf5Writer& h5, const std::vector<flowrule::SteadyPoint>& points);
void writeHstopTable(Hdf5Writer& h5, const std::vector<flowrule::HstopPoint>& points);

}  // namespace granflow::app
