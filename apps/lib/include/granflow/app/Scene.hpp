#pragma once
// Scene files (TOML, read with toml++) checked against a schema.
//
// A scene is a set of sections ([calibration], [material], ...); each section's keys, types,
// ranges, units and defaults are declared once, in SceneSchema.cpp, which is the single place
// defaults are documented (`granflow keys` prints it; docs/scene-keys.md is generated from it).
// Loading checks every section present against its schema: an unknown section or key, a
// wrong type or a value out of range is an InputError naming the file, the line and the
// allowed range. `--set section.key=value` overrides any key after the file is read.
// A subcommand asks only for the sections it needs; values of other sections are not built.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace granflow::app {

enum class KeyKind { Real, Integer, Bool, String, Choice, RealList };

struct KeySpec {
  std::string name;
  KeyKind kind = KeyKind::Real;
  std::string unit;           ///< "" for dimensionless; shown by `granflow keys`
  std::string doc;
  /// Default as TOML text ("0.4", "\"embedded\"", "[1.0, 1.5]"); empty: optional, no default.
  std::string defaultValue;
  double min = -1e300, max = 1e300;  ///< for Real, Integer, RealList elements
  bool minExclusive = false, maxExclusive = false;
  std::vector<std::string> choices;  ///< for Choice
};

struct SectionSpec {
  std::string name;
  std::string doc;
  std::vector<KeySpec> keys;
  /// An array of tables ([[campaign.ar]]): name is "parent.key", each element is its own
  /// section "parent.key[k]" (k from 0) with these keys and defaults.
  bool repeated = false;
  const KeySpec* find(std::string_view key) const;
};

/// Every section granflow knows (defined in SceneSchema.cpp).
const std::vector<SectionSpec>& sceneSchema();
/// The commands that read a section ("granflow runout, compare"; "" for an unknown name).
const char* sectionReaders(std::string_view section);
const SectionSpec& sectionSpec(std::string_view name);

using SceneValue = std::variant<double, long long, bool, std::string, std::vector<double>>;

class Scene {
 public:
  /// Reads `file` (empty path: no file, every key at its default), applies `overrides`
  /// ("section.key=value"), and keeps the values of `sections`. Throws InputError, also for a
  /// section in the file or in --set that this reader does not read (naming who reads it);
  /// `skipped` are sections the file may hold that this reader passes over on purpose (a
  /// campaign scene read for one of its runs).
  static Scene load(const std::filesystem::path& file, const std::vector<std::string>& sections,
                    const std::vector<std::string>& overrides, const std::vector<std::string>& skipped = {});

  double real(std::string_view section, std::string_view key) const;
  long long integer(std::string_view section, std::string_view key) const;
  bool flag(std::string_view section, std::string_view key) const;
  /// String and Choice keys.
  const std::string& text(std::string_view section, std::string_view key) const;
  const std::vector<double>& reals(std::string_view section, std::string_view key) const;
  /// A file named by a string key: a relative path given in the scene file is relative to the
  /// scene file's directory; one given by --set (or a default) to the working directory.
  std::filesystem::path inputPath(std::string_view section, std::string_view key) const;
  /// False for an optional key with no default that the scene does not set.
  bool has(std::string_view section, std::string_view key) const;
  /// Set by the file or --set (not left at its default).
  bool isSet(std::string_view section, std::string_view key) const;
  /// Elements of an array of tables ("campaign.ar"); each is the section element(name, k).
  std::size_t count(std::string_view repeatedSection) const;
  static std::string element(std::string_view repeatedSection, std::size_t k);
  std::optional<double> optionalReal(std::string_view section, std::string_view key) const;

  /// Where a value came from: "scene.toml:12", "--set material.mu=0.3" or "default".
  std::string location(std::string_view section, std::string_view key) const;
  /// An InputError about a value, prefixed with its location and name (for cross-key checks).
  [[noreturn]] void fail(std::string_view section, std::string_view key,
                         const std::string& message) const;

  /// The resolved scene (every kept key with its value) as TOML, for recording in outputs.
  std::string resolvedToml() const;
  const std::filesystem::path& file() const { return file_; }

 private:
  struct Entry {
    SceneValue value;
    std::string location;
  };
  const Entry& entry(std::string_view section, std::string_view key) const;
  std::filesystem::path file_;
  std::vector<std::string> sections_;
  std::map<std::string, Entry, std::less<>> values_;  // "section.key"
  std::map<std::string, std::size_t, std::less<>> counts_;  // elements of each loaded array of tables
};

/// A resolved scene's text (Scene::resolvedToml) without the line of one key, e.g. to compare two
/// runs' scenes but for their output directories; and that key's value as written there.
std::string resolvedWithout(const std::string& resolved, std::string_view section, std::string_view key);
std::optional<std::string> resolvedValue(const std::string& resolved, std::string_view section, std::string_view key);

/// `granflow keys`: the schema as a plain-text or Markdown table.
std::string describeSchema(bool markdown, const std::vector<std::string>& sections = {});

}  // namespace granflow::app
