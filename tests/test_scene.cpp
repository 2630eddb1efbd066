#include <catch2/catch.hpp>

#include "TestSupport.hpp"
#include "granflow/app/InputError.hpp"
#include "granflow/app/Scene.hpp"

using namespace granflow::app;
using granflow::test::TempDir;

namespace {
const std::vector<std::string> kSections{"calibration", "material", "output"};
}

TEST_CASE("Scene defaults come from the schema", "[scene]") {
  const Scene s = Scene::load({}, kSections, {});
  CHECK(s.text("calibration", "source") == "embedded");
  CHECK(s.real("calibration", "theta3_offset_deg") == 1.2);
  CHECK(s.text("material", "law") == "pouliquen_forterre");
  CHECK_FALSE(s.has("calibration", "gamma"));
  CHECK(s.location("material", "mu") == "default");
}

TEST_CASE("Scene values, integers as reals, and --set overrides", "[scene]") {
  TempDir d;
  const auto f = d.write("s.toml", "[material]\nlaw = \"coulomb\"\nmu = 1\n\n[output]\ndir = \"x\"\n");
  const Scene s = Scene::load(f, kSections, {"material.mu=0.35", "output.dir=results/run1", "calibration.gamma=0.1"});
  CHECK(s.text("material", "law") == "coulomb");
  CHECK(s.real("material", "mu") == 0.35);
  CHECK(s.location("material", "mu") == "--set material.mu=0.35");
  CHECK(s.location("material", "law") == f.string() + ":2");
  CHECK(s.text("output", "dir") == "results/run1");
  CHECK(s.optionalReal("calibration", "gamma") == Approx(0.1));
  const std::string toml = s.resolvedToml();
  CHECK(toml.find("mu = 0.35") != std::string::npos);
  CHECK(toml.find("law = 'coulomb'") != std::string::npos);
}

TEST_CASE("Scene errors name the file, line and allowed range", "[scene]") {
  TempDir d;
  SECTION("unknown key") {
    const auto f = d.write("a.toml", "[material]\nlaw = \"eq7\"\nmuu = 0.3\n");
    CHECK_THROWS_WITH(Scene::load(f, kSections, {}),
                      Catch::Contains(f.string() + ":3") && Catch::Contains("unknown key 'muu'") &&
                          Catch::Contains("known: law, ar, d_m, mu"));
  }
  SECTION("unknown section") {
    const auto f = d.write("b.toml", "\n[frictoin]\nmu = 0.3\n");
    CHECK_THROWS_WITH(Scene::load(f, kSections, {}), Catch::Contains(":2") && Catch::Contains("unknown section [frictoin]"));
  }
  SECTION("wrong type") {
    const auto f = d.write("c.toml", "[material]\nmu = \"high\"\n");
    CHECK_THROWS_WITH(Scene::load(f, kSections, {}),
                      Catch::Contains(f.string() + ":2") && Catch::Contains("expected a real"));
  }
  SECTION("out of range") {
    const auto f = d.write("d.toml", "[calibration]\ntheta3_offset_deg = 25\n");
    CHECK_THROWS_WITH(Scene::load(f, kSections, {}),
                      Catch::Contains(f.string() + ":2") && Catch::Contains("out of range") &&
                          Catch::Contains("[0, 20) deg"));
  }
  SECTION("bad choice") {
    const auto f = d.write("e.toml", "[material]\nlaw = \"mohr\"\n");
    CHECK_THROWS_WITH(Scene::load(f, kSections, {}), Catch::Contains("one of \"coulomb\""));
  }
  SECTION("syntax error") {
    const auto f = d.write("f.toml", "[material]\nmu = = 3\n");
    CHECK_THROWS_WITH(Scene::load(f, kSections, {}), Catch::Contains(f.string() + ":2") && Catch::Contains("syntax"));
  }
  SECTION("bad override") {
    CHECK_THROWS_WITH(Scene::load({}, kSections, {"material.mu=-1"}),
                      Catch::Contains("--set material.mu=-1") && Catch::Contains("[0, 10]"));
    CHECK_THROWS_WITH(Scene::load({}, kSections, {"material.nope=1"}), Catch::Contains("unknown key 'nope'"));
    CHECK_THROWS_WITH(Scene::load({}, kSections, {"frictionmu"}), Catch::Contains("section.key=value"));
    CHECK_THROWS_WITH(Scene::load({}, kSections, {"material.mu=abc"}), Catch::Contains("cannot read 'abc'"));
    // A newline would let the value add a key of its own (TOML reads "v = 0.3\nar = 3" as two keys).
    CHECK_THROWS_WITH(Scene::load({}, kSections, {"material.mu=0.3\nar = 3"}),
                      Catch::Contains("--set material.mu=0.3\\x0aar = 3") && Catch::Contains("control character"));
    CHECK_THROWS_WITH(Scene::load({}, kSections, {std::string("material.mu=0.3\0", 16)}), Catch::Contains("\\x00"));
  }
  SECTION("missing file") {
    CHECK_THROWS_WITH(Scene::load(d / "none.toml", kSections, {}), Catch::Contains("no such scene file"));
  }
}

TEST_CASE("A subcommand builds only the sections it asks for", "[scene]") {
  const Scene s = Scene::load({}, {"output"}, {});
  CHECK(s.text("output", "dir") == "out");
  CHECK_THROWS_WITH(s.real("material", "mu"), Catch::Contains("was not loaded"));
}

TEST_CASE("docs/scene-keys.md is the output of `granflow keys --markdown`", "[scene][docs]") {
  std::ifstream in(std::string(GRANFLOW_SOURCE_DIR) + "/docs/scene-keys.md");
  REQUIRE(in);
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string generated = describeSchema(true);
  INFO("regenerate with: scripts/update-docs.sh");
  CHECK(doc.find(generated) != std::string::npos);
}
