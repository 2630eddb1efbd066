#pragma once
// The fit of a campaign's tables and its outputs, shared by `granflow fit` and `granflow
// campaign`: Eq. 1, Eq. 2 and Eq. 9 per AR and Eq. 4 across AR (flowrule::fitCampaign), the
// table in the paper's Table 2 layout, and calibration.csv, sigmoid.csv, steady_points.csv,
// hstop_points.csv, calibration.h5 and the fit figures in one directory.
#include <filesystem>
#include <ostream>
#include <string>

#include "granflow/app/ContractTables.hpp"
#include "granflow/flowrule/CampaignFit.hpp"

namespace granflow::app {

class RunRecord;

struct FitRequest {
  bool gamma = false;    ///< fit Fr = beta h/h_stop - gamma
  bool figures = true;
  std::string origin;    ///< what the tables are, for the calibration's source text and the CSV comments
};

/// Checks that every AR has enough rows (InputError naming the table and its lines), fits,
/// prints the table to `out` and writes the outputs into `dir` (all or none).
flowrule::CampaignFit fitAndWrite(const SteadyTable& steady, const HstopTable& hstop, const std::filesystem::path& dir,
                                  const FitRequest& request, const RunRecord& record, std::ostream& out, std::ostream& warn);

/// The fitted table (paper Table 2 layout) as text.
void printFitTable(const flowrule::CampaignFit& fit, std::ostream& out);

}  // namespace granflow::app
