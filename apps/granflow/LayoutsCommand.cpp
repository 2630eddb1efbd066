// granflow layouts: every HDF5 output's datasets with units and descriptions.
#include <iostream>

#include "Commands.hpp"
#include "granflow/app/OutputLayout.hpp"

namespace granflow::cli {

void addLayoutsCommand(CLI::App& app, Runner& run) {
  auto* cmd = app.add_subcommand("layouts", "list the datasets of each HDF5 output with units (docs/output-layouts.md)");
  cmd->callback([&run] {
    run = [] {
      std::cout << app::outputLayoutsMarkdown();
      return 0;
    };
  });
}

}  // namespace granflow::cli
