// A run's outputs are committed all or none (OutputStage).
#include <catch2/catch.hpp>

#include <fstream>

#include "TestSupport.hpp"
#include "granflow/app/InputError.hpp"
#include "granflow/app/OutputStage.hpp"

using namespace granflow;
using granflow::test::TempDir;

TEST_CASE("Outputs are committed all or none: a blocked rename replaces nothing and leaves no temporaries", "[output]") {
  TempDir d;
  const auto dir = d / "o";
  {
    app::OutputStage first(dir);
    first.writeText("a.csv", "old a\n");
    first.writeText("b.csv", "old b\n");
    REQUIRE(first.commit().size() == 2);
  }
  // A directory where the second output goes: found before the first is replaced.
  std::filesystem::remove(dir / "b.csv");
  std::filesystem::create_directory(dir / "b.csv");
  {
    app::OutputStage second(dir);
    second.writeText("a.csv", "new a\n");
    second.writeText("b.csv", "new b\n");
    second.writeText("c.csv", "new c\n");
    CHECK_THROWS_WITH(second.commit(), Catch::Contains("b.csv: cannot write this output, a directory is in its place"));
  }
  CHECK(test::slurp(dir / "a.csv") == "old a\n");
  CHECK_FALSE(std::filesystem::exists(dir / "c.csv"));
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    INFO(e.path());
    ++entries;
  }
  CHECK(entries == 2);  // a.csv and the directory: no temporaries, nothing set aside
  // With the way clear, the new outputs replace the old ones together.
  std::filesystem::remove(dir / "b.csv");
  app::OutputStage third(dir);
  third.writeText("a.csv", "new a\n");
  third.writeText("b.csv", "new b\n");
  CHECK(third.commit().size() == 2);
  CHECK(test::slurp(dir / "a.csv") == "new a\n");
  CHECK(test::slurp(dir / "b.csv") == "new b\n");
}
