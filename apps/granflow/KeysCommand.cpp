// granflow keys: every scene key with its type, unit, default and allowed range.
#include <iostream>

#include "Commands.hpp"
#include "granflow/app/Scene.hpp"

namespace granflow::cli {

void addKeysCommand(CLI::App& app, Runner& run) {
  auto* cmd = app.add_subcommand("keys", "list scene sections and keys with units, defaults and ranges");
  auto sections = std::make_shared<std::vector<std::string>>();
  auto markdown = std::make_shared<bool>(false);
  cmd->add_option("sections", *sections, "only these sections");
  cmd->add_flag("--markdown", *markdown, "print Markdown tables (docs/scene-keys.md is this output)");
  cmd->callback([&run, sections, markdown] {
    run = [sections, markdown] {
      for (const auto& s : *sections) (void)app::sectionSpec(s);
      std::cout << app::describeSchema(*markdown, *sections);
      return 0;
    };
  });
}

}  // namespace granflow::cli
