#include "granflow/app/Scene.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <toml++/toml.h>

#include "granflow/app/InputError.hpp"

namespace granflow::app {
namespace {

std::string kindName(const KeySpec& k) {
  switch (k.kind) {
    case KeyKind::Real: return "real";
    case KeyKind::Integer: return "integer";
    case KeyKind::Bool: return "boolean";
    case KeyKind::String: return "string";
    case KeyKind::Choice: return "string";
    case KeyKind::RealList: return "list of reals";
  }
  return "?";
}

std::string formatNumber(double x) {
  std::ostringstream s;
  s << std::setprecision(12) << x;
  return s.str();
}

std::string rangeText(const KeySpec& k) {
  if (k.kind == KeyKind::Choice) {
    std::string s = "one of ";
    for (std::size_t i = 0; i < k.choices.size(); ++i) s += (i ? ", " : "") + ("\"" + k.choices[i] + "\"");
    return s;
  }
  if (k.kind != KeyKind::Real && k.kind != KeyKind::Integer && k.kind != KeyKind::RealList) return "";
  const bool hasMin = k.min > -1e299, hasMax = k.max < 1e299;
  if (!hasMin && !hasMax) return "";
  std::string s = k.kind == KeyKind::RealList ? "elements in " : "";
  s += hasMin ? (k.minExclusive ? "(" : "[") + formatNumber(k.min) : "(-inf";
  s += ", ";
  s += hasMax ? formatNumber(k.max) + (k.maxExclusive ? ")" : "]") : "inf)";
  if (!k.unit.empty()) s += " " + k.unit;
  return s;
}

bool inRange(const KeySpec& k, double v) {
  if (!std::isfinite(v)) return false;
  if (k.minExclusive ? !(v > k.min) : !(v >= k.min)) return false;
  if (k.maxExclusive ? !(v < k.max) : !(v <= k.max)) return false;
  return true;
}

[[noreturn]] void badValue(const std::string& where, const std::string& qualified, const KeySpec& k,
                           const std::string& what) {
  std::string msg = where + ": " + qualified + ": " + what;
  const std::string range = rangeText(k);
  if (!range.empty()) msg += " (allowed: " + range + ")";
  throw InputError(msg);
}

SceneValue convert(const toml::node& node, const KeySpec& k, const std::string& where,
                   const std::string& qualified) {
  auto typeError = [&]() -> SceneValue {
    badValue(where, qualified, k, "expected a " + kindName(k));
  };
  switch (k.kind) {
    case KeyKind::Real: {
      if (!node.is_number()) return typeError();
      const double v = node.value<double>().value();
      if (!inRange(k, v)) badValue(where, qualified, k, formatNumber(v) + " is out of range");
      return v;
    }
    case KeyKind::Integer: {
      if (!node.is_integer()) return typeError();
      const auto v = node.value<long long>().value();
      if (!inRange(k, static_cast<double>(v)))
        badValue(where, qualified, k, std::to_string(v) + " is out of range");
      return v;
    }
    case KeyKind::Bool:
      if (!node.is_boolean()) return typeError();
      return node.value<bool>().value();
    case KeyKind::String:
      if (!node.is_string()) return typeError();
      return node.value<std::string>().value();
    case KeyKind::Choice: {
      if (!node.is_string()) return typeError();
      const std::string v = node.value<std::string>().value();
      if (std::find(k.choices.begin(), k.choices.end(), v) == k.choices.end())
        badValue(where, qualified, k, "\"" + v + "\" is not a known value");
      return v;
    }
    case KeyKind::RealList: {
      const toml::array* arr = node.as_array();
      if (!arr) badValue(where, qualified, k, "expected a list of reals");
      std::vector<double> out;
      for (const auto& el : *arr) {
        if (!el.is_number()) badValue(where, qualified, k, "expected a list of reals");
        const double v = el.value<double>().value();
        if (!inRange(k, v)) badValue(where, qualified, k, formatNumber(v) + " is out of range");
        out.push_back(v);
      }
      return out;
    }
  }
  return typeError();
}

std::string valueToToml(const SceneValue& v) {
  struct V {
    std::string operator()(double x) const {
      std::string s = formatNumber(x);
      if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
      return s;
    }
    std::string operator()(long long x) const { return std::to_string(x); }
    std::string operator()(bool x) const { return x ? "true" : "false"; }
    std::string operator()(const std::string& x) const {
      std::ostringstream s;
      s << toml::value<std::string>(x);
      return s.str();
    }
    std::string operator()(const std::vector<double>& x) const {
      std::string s = "[";
      for (std::size_t i = 0; i < x.size(); ++i) s += (i ? ", " : "") + (*this)(x[i]);
      return s + "]";
    }
  };
  return std::visit(V{}, v);
}

std::string lineOf(const std::filesystem::path& file, const toml::source_region& src) {
  return file.string() + ":" + std::to_string(src.begin.line);
}

}  // namespace

const KeySpec* SectionSpec::find(std::string_view key) const {
  for (const auto& k : keys) if (k.name == key) return &k;
  return nullptr;
}

namespace {
const SectionSpec* findSection(std::string_view name) {
  for (const auto& s : sceneSchema()) if (s.name == name) return &s;
  return nullptr;
}
}  // namespace

const SectionSpec& sectionSpec(std::string_view name) {
  if (const SectionSpec* s = findSection(name)) return *s;
  throw InputError("internal: no scene section [" + std::string(name) + "]");
}

namespace {

// Does a reader of `sections` read section `name` (an array of tables [[a.b]] counts as its [a])?
bool reads(const std::vector<std::string>& sections, const std::string& name) {
  return std::any_of(sections.begin(), sections.end(), [&](const std::string& s) { return s == name || s.rfind(name + ".", 0) == 0; });
}

// "[material] is not read by this command (it reads [chute] [contact] [output]); [material] is read by `granflow runout`, ..."
std::string notRead(const std::string& name, const std::vector<std::string>& sections) {
  std::string mine;
  for (const auto& s : sections) mine += (mine.empty() ? "[" : " [") + s + "]";
  const std::string who = sectionReaders(name);
  return "section [" + name + "] is not read by this command (it reads " + mine + "); remove it, or give the scene to " +
         (who.empty() ? std::string("the command that reads it") : who);
}

}  // namespace

Scene Scene::load(const std::filesystem::path& file, const std::vector<std::string>& sections,
                  const std::vector<std::string>& overrides, const std::vector<std::string>& skipped) {
  Scene scene;
  scene.file_ = file;
  scene.sections_ = sections;
  std::map<std::string, Entry, std::less<>> all;
  std::map<std::string, std::size_t, std::less<>> counts;  // arrays of tables in the file

  auto knownSections = [] {
    std::string s;
    for (const auto& sec : sceneSchema()) s += (s.empty() ? "" : ", ") + ("[" + sec.name + "]");
    return s;
  };

  if (!file.empty()) {
    requireRegularFile(file, "scene file");
    toml::table root;
    try {
      root = toml::parse_file(file.string());
    } catch (const toml::parse_error& e) {
      throw InputError(file.string() + ":" + std::to_string(e.source().begin.line) +
                       ": TOML syntax error: " + std::string(e.description()));
    }
    for (auto&& [secKey, secNode] : root) {
      const std::string secName(secKey.str());
      const SectionSpec* spec = findSection(secName);
      if (!spec || spec->repeated)
        throw InputError(lineOf(file, secKey.source()) + ": unknown section [" + secName +
                         "] (known: " + knownSections() + ")");
      const toml::table* tbl = secNode.as_table();
      if (!tbl)
        throw InputError(lineOf(file, secKey.source()) + ": '" + secName + "' must be a section [" +
                         secName + "]");
      if (!reads(sections, secName) && !reads(skipped, secName))
        throw InputError(lineOf(file, secKey.source()) + ": " + notRead(secName, sections));
      // One table's keys against its spec, stored as "<prefix>.<key>".
      auto readTable = [&](const toml::table& t, const SectionSpec& sp, const std::string& prefix,
                           const std::string& shown) {
        for (auto&& [key, node] : t) {
          const std::string keyName(key.str());
          if (const SectionSpec* r = findSection(prefix + "." + keyName); r && r->repeated) continue;  // read below
          const std::string qualified = prefix + "." + keyName;
          const KeySpec* k = sp.find(keyName);
          if (!k) {
            std::string known;
            for (const auto& kk : sp.keys) known += (known.empty() ? "" : ", ") + kk.name;
            throw InputError(lineOf(file, key.source()) + ": unknown key '" + keyName + "' in " + shown +
                             " (known: " + known + ")");
          }
          const std::string where = lineOf(file, node.source());
          all[qualified] = Entry{convert(node, *k, where, qualified), where};
        }
      };
      readTable(*tbl, *spec, secName, "[" + secName + "]");
      for (auto&& [key, node] : *tbl) {
        const std::string arrayName = secName + "." + std::string(key.str());
        const SectionSpec* repeated = findSection(arrayName);
        if (!repeated || !repeated->repeated) continue;
        const toml::array* arr = node.as_array();
        if (!arr || !arr->is_array_of_tables())
          throw InputError(lineOf(file, key.source()) + ": '" + arrayName + "' must be an array of tables [[" +
                           arrayName + "]]");
        for (std::size_t e = 0; e < arr->size(); ++e)
          readTable(*arr->get(e)->as_table(), *repeated, element(arrayName, e),
                    "[[" + arrayName + "]] (entry " + std::to_string(e + 1) + ")");
        counts[arrayName] = arr->size();
      }
    }
  }

  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    const auto dot = o.find('.');
    const std::string where = "--set " + o;
    if (eq == std::string::npos || dot == std::string::npos || dot > eq)
      throw InputError(printable(where) + ": expected section.key=value");
    // One value on one line: a newline would let the value's text add keys of its own.
    if (std::any_of(o.begin(), o.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }))
      throw InputError(printable(where) + ": a control character (newline, tab, NUL...) in the value; give one value per --set");
    std::string secName = o.substr(0, dot);
    std::string keyName = o.substr(dot + 1, eq - dot - 1);
    const std::string text = o.substr(eq + 1);
    std::string stored = secName;  // the section part of the stored name
    if (const auto inner = keyName.find('.'); inner != std::string::npos && keyName.find('[') == std::string::npos) {
      const std::string arrayName = secName + "." + keyName.substr(0, inner);
      if (const SectionSpec* rep = findSection(arrayName); rep && rep->repeated)
        throw InputError(where + ": [[" + arrayName + "]] is an array of tables: name the entry, e.g. --set " + arrayName + "[0]." +
                         keyName.substr(inner + 1) + "=...");
    }
    // An element of an array of tables: --set campaign.ar[1].key=value (the entry must exist).
    if (const auto open = keyName.find('['); open != std::string::npos) {
      const auto close = keyName.find("].", open);
      const std::string arrayName = secName + "." + keyName.substr(0, open);
      const SectionSpec* rep = findSection(arrayName);
      if (!rep || !rep->repeated || close == std::string::npos)
        throw InputError(where + ": expected section.key=value, or array.name[index].key=value for an array of tables");
      const std::string index = keyName.substr(open + 1, close - open - 1);
      const auto have = counts.count(arrayName) ? counts[arrayName] : 0;
      if (index.empty() || index.size() > 6 || !std::all_of(index.begin(), index.end(), [](char c) { return c >= '0' && c <= '9'; }) ||
          std::stoul(index) >= have)
        throw InputError(where + ": [[" + arrayName + "]] has " + std::to_string(have) + " entries in the scene; index '" + index +
                         "' must be one of 0.." + (have ? std::to_string(have - 1) : std::string("(none)")) +
                         " (--set changes an entry's key; it cannot add entries)");
      stored = element(arrayName, std::stoul(index));
      secName = arrayName;
      keyName = keyName.substr(close + 2);
    }
    const SectionSpec* spec = findSection(secName);
    if (!spec) throw InputError(where + ": unknown section [" + secName + "] (known: " + knownSections() + ")");
    const std::string top = secName.substr(0, secName.find('.'));
    if (!reads(sections, top) && !reads(sections, secName) && !reads(skipped, top)) throw InputError(where + ": " + notRead(top, sections));
    const KeySpec* k = spec->find(keyName);
    if (!k) throw InputError(where + ": unknown key '" + keyName + "' in [" + secName + "]");
    const std::string qualified = stored + "." + keyName;
    SceneValue value;
    toml::table parsed;
    bool ok = true;
    try {
      parsed = toml::parse("v = " + text);
    } catch (const toml::parse_error&) {
      ok = false;
    }
    const bool wantsText = k->kind == KeyKind::String || k->kind == KeyKind::Choice;
    if (ok && !(wantsText && !parsed["v"].is_string())) {
      value = convert(*parsed.get("v"), *k, where, qualified);
    } else if (wantsText) {
      toml::table t;
      t.insert("v", text);
      value = convert(*t.get("v"), *k, where, qualified);
    } else {
      badValue(where, qualified, *k, "cannot read '" + text + "' as a " + kindName(*k));
    }
    all[qualified] = Entry{std::move(value), where};
  }

  // Each kept section's keys, or for an array of tables each entry's.
  std::vector<std::pair<std::string, const SectionSpec*>> kept;
  for (const auto& secName : sections) {
    const SectionSpec& spec = sectionSpec(secName);
    if (!spec.repeated) {
      kept.emplace_back(secName, &spec);
      continue;
    }
    const std::size_t n = counts.count(secName) ? counts[secName] : 0;
    scene.counts_[secName] = n;
    for (std::size_t e = 0; e < n; ++e) kept.emplace_back(element(secName, e), &spec);
  }
  for (const auto& [secName, specPtr] : kept) {
    const SectionSpec& spec = *specPtr;
    if (secName == "output")
      if (auto it = all.find("output.dir"); it != all.end() && std::holds_alternative<std::string>(it->second.value) &&
                                            std::get<std::string>(it->second.value).empty())
        throw InputError(it->second.location + ": output.dir must not be empty (the directory results go to)");
    for (const auto& k : spec.keys) {
      const std::string qualified = secName + "." + k.name;
      auto it = all.find(qualified);
      if (it != all.end()) {
        scene.values_[qualified] = it->second;
      } else if (!k.defaultValue.empty()) {
        const toml::table parsed = toml::parse("v = " + k.defaultValue);
        scene.values_[qualified] =
            Entry{convert(*parsed.get("v"), k, "default", qualified), "default"};
      }
    }
  }
  return scene;
}

const Scene::Entry& Scene::entry(std::string_view section, std::string_view key) const {
  const std::string qualified = std::string(section) + "." + std::string(key);
  auto it = values_.find(qualified);
  if (it == values_.end()) {
    const std::string_view base = section.substr(0, section.find('['));
    if (std::find(sections_.begin(), sections_.end(), base) == sections_.end())
      throw InputError("internal: section [" + std::string(section) + "] was not loaded");
    throw InputError((file_.empty() ? std::string("scene") : file_.string()) + ": [" +
                     std::string(section) + "] " + std::string(key) +
                     " must be set (it has no default)");
  }
  return it->second;
}

std::size_t Scene::count(std::string_view section) const {
  const auto it = counts_.find(section);
  if (it == counts_.end()) throw InputError("internal: array of tables [[" + std::string(section) + "]] was not loaded");
  return it->second;
}

std::string Scene::element(std::string_view section, std::size_t k) {
  return std::string(section) + "[" + std::to_string(k) + "]";
}

bool Scene::has(std::string_view section, std::string_view key) const {
  return values_.find(std::string(section) + "." + std::string(key)) != values_.end();
}

bool Scene::isSet(std::string_view section, std::string_view key) const {
  const auto it = values_.find(std::string(section) + "." + std::string(key));
  return it != values_.end() && it->second.location != "default";
}

double Scene::real(std::string_view s, std::string_view k) const {
  return std::get<double>(entry(s, k).value);
}
long long Scene::integer(std::string_view s, std::string_view k) const {
  return std::get<long long>(entry(s, k).value);
}
bool Scene::flag(std::string_view s, std::string_view k) const { return std::get<bool>(entry(s, k).value); }
const std::string& Scene::text(std::string_view s, std::string_view k) const {
  return std::get<std::string>(entry(s, k).value);
}
const std::vector<double>& Scene::reals(std::string_view s, std::string_view k) const {
  return std::get<std::vector<double>>(entry(s, k).value);
}
std::filesystem::path Scene::inputPath(std::string_view s, std::string_view k) const {
  const std::filesystem::path p(text(s, k));
  if (p.empty() || p.is_absolute() || file_.empty()) return p;
  const std::string& where = entry(s, k).location;
  if (where == "default" || where.rfind("--set", 0) == 0) return p;
  return file_.parent_path() / p;
}

std::optional<double> Scene::optionalReal(std::string_view s, std::string_view k) const {
  if (!has(s, k)) return std::nullopt;
  return real(s, k);
}

std::string Scene::location(std::string_view s, std::string_view k) const {
  const auto it = values_.find(std::string(s) + "." + std::string(k));
  return it == values_.end() ? "unset" : it->second.location;
}

void Scene::fail(std::string_view s, std::string_view k, const std::string& message) const {
  throw InputError(location(s, k) + ": " + std::string(s) + "." + std::string(k) + ": " + message);
}

std::string Scene::resolvedToml() const {
  std::ostringstream out;
  auto keys = [&](const std::string& stored, const SectionSpec& spec) {
    for (const auto& k : spec.keys) {
      const auto it = values_.find(stored + "." + k.name);
      if (it != values_.end()) out << k.name << " = " << valueToToml(it->second.value) << "\n";
    }
    out << "\n";
  };
  for (const auto& secName : sections_) {
    const SectionSpec& spec = sectionSpec(secName);
    if (!spec.repeated) {
      out << "[" << secName << "]\n";
      keys(secName, spec);
      continue;
    }
    for (std::size_t e = 0; e < count(secName); ++e) {
      out << "[[" << secName << "]]\n";
      keys(element(secName, e), spec);
    }
  }
  return out.str();
}

namespace {
// Walks a resolved scene's lines; `each(line, isKey)` sees every line, isKey true for the key's.
template <class F>
void resolvedLines(const std::string& resolved, std::string_view section, std::string_view key, F each) {
  const std::string header = "[" + std::string(section) + "]", prefix = std::string(key) + " = ";
  std::istringstream in(resolved);
  std::string line, current;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '[') current = line;
    each(line, current == header && line.rfind(prefix, 0) == 0);
  }
}
}  // namespace

std::string resolvedWithout(const std::string& resolved, std::string_view section, std::string_view key) {
  std::string out;
  resolvedLines(resolved, section, key, [&](const std::string& line, bool isKey) {
    if (!isKey) out += line + "\n";
  });
  return out;
}

std::optional<std::string> resolvedValue(const std::string& resolved, std::string_view section, std::string_view key) {
  std::optional<std::string> value;
  resolvedLines(resolved, section, key, [&](const std::string& line, bool isKey) {
    if (isKey) value = line.substr(key.size() + 3);
  });
  return value;
}

std::string describeSchema(bool markdown, const std::vector<std::string>& sections) {
  std::ostringstream out;
  for (const auto& sec : sceneSchema()) {
    if (!sections.empty() && std::find(sections.begin(), sections.end(), sec.name) == sections.end())
      continue;
    const std::string heading = sec.repeated ? "[[" + sec.name + "]]" : "[" + sec.name + "]";
    if (markdown) {
      out << "### " << heading << "\n\n" << sec.doc << (*sectionReaders(sec.name) ? std::string(" Read by: ") + sectionReaders(sec.name) + "." : std::string()) << "\n\n"
          << "| key | type | unit | default | allowed | meaning |\n|---|---|---|---|---|---|\n";
      for (const auto& k : sec.keys)
        out << "| `" << k.name << "` | " << kindName(k) << " | " << (k.unit.empty() ? "-" : k.unit)
            << " | " << (k.defaultValue.empty() ? "(unset)" : "`" + k.defaultValue + "`") << " | "
            << rangeText(k) << " | " << k.doc << " |\n";
      out << "\n";
    } else {
      out << heading << "  " << sec.doc << "\n";
      for (const auto& k : sec.keys) {
        out << "  " << std::left << std::setw(22) << k.name << " "
            << std::setw(14) << (k.defaultValue.empty() ? "(unset)" : k.defaultValue) << " "
            << k.doc;
        if (!k.unit.empty()) out << " [" << k.unit << "]";
        const std::string r = rangeText(k);
        if (!r.empty()) out << "; " << r;
        out << "\n";
      }
      out << "\n";
    }
  }
  return out.str();
}

}  // namespace granflow::app
