#pragma once
// Checks an HDF5 output against its documented layout (granflow/app/OutputLayout.hpp) both
// ways: every dataset documented (with its units and description attributes), every dataset
// documented for this run present. `holds`: the `when` conditions true for the run.
#include <catch2/catch.hpp>

#include <filesystem>
#include <set>
#include <string>

#include "granflow/app/Hdf5File.hpp"
#include "granflow/app/OutputLayout.hpp"

namespace granflow::test {

inline void checkAgainstLayout(const std::filesystem::path& file, const app::FileLayout& layout,
                               const std::set<std::string>& holds) {
  INFO(file.string() << " against " << layout.id);
  app::Hdf5Reader h5(file);
  CHECK_THAT(h5.stringAttribute("/", "layout"), Catch::StartsWith(layout.id + " "));
  std::vector<std::string> written;
  for (const auto& o : h5.objects()) {
    if (!o.dataset) continue;
    written.push_back(o.path);
    INFO("dataset " << o.path);
    const app::DatasetDoc* doc = layout.find(o.path);
    REQUIRE(doc != nullptr);  // nothing undocumented
    CHECK(h5.stringAttribute(o.path, "units") == doc->units);
    CHECK(h5.stringAttribute(o.path, "description") == doc->description);
    CHECK((doc->when.empty() || holds.count(doc->when) == 1));  // nor written where the docs say it is not
  }
  // Attribute names state their unit (docs/output-layouts.md, conventions).
  std::vector<std::string> objects{"/"};
  for (const auto& o : h5.objects()) objects.push_back(o.path);
  for (const auto& o : objects)
    for (const auto& name : h5.attributeNames(o)) {
      if (name == "units" || name == "description") continue;  // a dataset's own documentation
      INFO("attribute " << name << " of " << o);
      CHECK(app::attributeNameStatesUnit(name));
    }
  for (const auto& doc : layout.datasets) {
    if (!doc.when.empty() && holds.count(doc.when) == 0) continue;
    INFO("documented " << doc.path << " (" << (doc.when.empty() ? "always" : doc.when) << ")");
    bool found = false;
    for (const auto& p : written) found = found || doc.matches(p);
    CHECK(found);  // nothing documented but missing
  }
}

}  // namespace granflow::test
