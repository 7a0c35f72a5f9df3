#pragma once
// What a config key is: config::Param (unit, allowed range, help), given once per key as the third
// argument of Visit in a config struct's Serialize, next to the field that holds its default.
// CheckParams walks Serialize and enforces every declared range; config/default.yaml is generated
// from the same declarations (`quadloop config --defaults`), so nothing else restates them.
//
// Lives in config/ (header-only, std + Eigen) because planner/ and controller/ both declare keys
// and may not depend on each other or on sim/: one header next to the files it describes, rather
// than a copy in each module.
//
// Range grammar (Param::range), shown verbatim in messages and in default.yaml:
//   ""                     numbers: finite; strings, bools: anything
//   "> a" ">= a" "< a" "<= a"   one bound          "(a, b]" "[a, b]" "[a, b)" "(a, b)"  interval
//   "x | y | z"            choices (strings or integers); an enum key declares "": its choices
//                          are its EnumNames table (below)
//   "each <range>"         every component of a vector ("each" alone: finite)
//   "even <range>"         an even integer in the range
//   "auto or <range>"      a number in the range, or the word `auto` (held as NaN, AutoValue(),
//                          until the scenario is resolved; IsAuto tells)
//   any of them followed by "(note)" or "; note": text shown with the range, not checked.
#include <Eigen/Core>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace quadloop::config {

/// One key's declaration. Its default is the field's in-class initialiser.
struct Param {
  const char* unit = "";   // e.g. "m/s"; "" for unitless or non-numeric keys
  const char* range = "";  // allowed values, grammar above
  const char* help = "";   // one sentence: what the key does
  bool elsewhere = false;  // the effective default comes from elsewhere (e.g. the world file):
                           // default.yaml lists the key commented out
};

/// What a number key declared "auto or <range>" holds while it is `auto` (not yet resolved).
inline double AutoValue() { return std::numeric_limits<double>::quiet_NaN(); }
inline bool IsAuto(double v) { return std::isnan(v); }
/// Whether the range spec `range` admits the word `auto` ("auto or ...").
inline bool AdmitsAuto(const char* range) {
  return std::string(range).compare(0, 8, "auto or ") == 0;
}

/// The one shape of a bad-value message: "<key>: <value>: [<problem>; ]allowed <allowed>".
/// Loaders prefix it with the file ("<file>: <key.path>: <value>: allowed <...>").
inline std::string BadValueMessage(const std::string& key, const std::string& value,
                                   const std::string& allowed, const std::string& problem = "") {
  return key + ": " + value + ": " + (problem.empty() ? "" : problem + "; ") + "allowed " + allowed;
}

/// Throws std::invalid_argument(BadValueMessage(...)): cross-field checks in Validate() use it.
[[noreturn]] inline void FailValue(const std::string& key, const std::string& value,
                                   const std::string& allowed) {
  throw std::invalid_argument(BadValueMessage(key, value, allowed));
}

/// A value as messages show it: numbers as std::ostream prints them (NaN as "nan", also in an
/// "auto or" key: an admitted `auto` never reaches a message), vectors as "[x, y, z]".
inline std::string FormatValue(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
inline std::string FormatValue(int v) { return std::to_string(v); }
inline std::string FormatValue(std::int64_t v) { return std::to_string(v); }
inline std::string FormatValue(std::uint64_t v) { return std::to_string(v); }
inline std::string FormatValue(bool v) { return v ? "true" : "false"; }
inline std::string FormatValue(const std::string& v) { return v.empty() ? "\"\"" : v; }
inline std::string FormatValue(const Eigen::Vector3d& v) {
  return "[" + FormatValue(v.x()) + ", " + FormatValue(v.y()) + ", " + FormatValue(v.z()) + "]";
}

// Choice keys are enum classes. Next to the enum, in its namespace (found by argument-dependent
// lookup), one table gives each enumerator the name YAML, JSON and messages use:
//   enum class Integrator { kEuler, kRk4 };
//   inline const auto& EnumNames(Integrator) {
//     static constexpr config::EnumName<Integrator> kNames[] = {{Integrator::kEuler, "euler"},
//                                                               {Integrator::kRk4, "rk4"}};
//     return kNames;
//   }
// The archives read and write the names; the allowed range is the names joined by " | "
// (ChoicesText), so an enum key's Param::range stays "" (ParamChecker refuses anything else) and
// the choices are declared once, in the table.

/// One enumerator of a choice key and its name.
template <typename E>
struct EnumName {
  E value;
  const char* name;
};

/// True for an enum with an EnumNames table.
template <typename T, typename = void>
struct IsChoice : std::false_type {};
template <typename T>
struct IsChoice<T, std::void_t<decltype(EnumNames(std::declval<T>()))>> : std::is_enum<T> {};
template <typename T>
inline constexpr bool kIsChoice = IsChoice<T>::value;

/// The name of `value`; nullptr for a value outside the table (a cast, a programmer error).
template <typename E, typename = std::enable_if_t<kIsChoice<E>>>
const char* NameOf(E value) {
  for (const auto& e : EnumNames(value)) {
    if (e.value == value) return e.name;
  }
  return nullptr;
}

/// The name of `value`, or its number for a value outside the table (for messages).
template <typename E, typename = std::enable_if_t<kIsChoice<E>>>
std::string ToString(E value) {
  const char* name = NameOf(value);
  return name ? std::string(name) : std::to_string(static_cast<std::underlying_type_t<E>>(value));
}

/// Every name of E in table order, joined by " | " ("none | constant | gusts | dryden").
template <typename E, typename = std::enable_if_t<kIsChoice<E>>>
std::string ChoicesText() {
  std::string out;
  for (const auto& e : EnumNames(E{})) out += (out.empty() ? "" : " | ") + std::string(e.name);
  return out;
}

/// Strict parse: the enumerator named exactly `text` into *out; false (and *out untouched) if no
/// name matches.
template <typename E, typename = std::enable_if_t<kIsChoice<E>>>
bool FromString(const std::string& text, E* out) {
  for (const auto& e : EnumNames(E{})) {
    if (text == e.name) {
      *out = e.value;
      return true;
    }
  }
  return false;
}

/// Strict parse that throws std::invalid_argument "<key>: <text>: allowed <choices>".
template <typename E, typename = std::enable_if_t<kIsChoice<E>>>
E ParseChoice(const std::string& key, const std::string& text) {
  E value{};
  if (!FromString(text, &value)) {
    throw std::invalid_argument(BadValueMessage(key, FormatValue(text), ChoicesText<E>()));
  }
  return value;
}

/// A parsed Param::range.
struct Range {
  bool each = false;
  bool even = false;
  bool admits_auto = false;  // "auto or <range>"
  bool has_lo = false, lo_open = false, has_hi = false, hi_open = false;
  double lo = 0.0, hi = 0.0;
  std::vector<std::string> choices;
  std::string text;  // the spec as written ("finite" for an empty numeric spec)

  /// Throws std::logic_error for a spec outside the grammar (a programmer error).
  static Range Parse(const std::string& spec) {
    Range r;
    r.text = spec;
    std::string s = spec;
    auto bad = [&]() { throw std::logic_error("config::Range: malformed range '" + spec + "'"); };
    auto strip_prefix = [&](const char* p) {
      const std::string pre = p;
      if (s.compare(0, pre.size(), pre) != 0) return false;
      s = s.substr(pre.size());
      return true;
    };
    auto number = [&](size_t* pos) {
      const char* begin = s.c_str() + *pos;
      char* end = nullptr;
      const double v = std::strtod(begin, &end);
      if (end == begin) bad();
      *pos += static_cast<size_t>(end - begin);
      return v;
    };
    auto skip_spaces = [&](size_t* pos) {
      while (*pos < s.size() && s[*pos] == ' ') ++*pos;
    };
    if (strip_prefix("auto or ")) r.admits_auto = true;
    if (strip_prefix("each")) {
      r.each = true;
      if (!s.empty() && s[0] != ' ') bad();
      while (!s.empty() && s[0] == ' ') s.erase(0, 1);
    }
    if (strip_prefix("even ")) r.even = true;
    size_t pos = 0;
    if (s.empty() || s[0] == ';') {
      // no bound: finite / anything (the rest is a note)
    } else if (s[0] == '(' || s[0] == '[') {
      r.has_lo = r.has_hi = true;
      r.lo_open = s[0] == '(';
      pos = 1;
      skip_spaces(&pos);
      r.lo = number(&pos);
      skip_spaces(&pos);
      if (pos >= s.size() || s[pos] != ',') bad();
      ++pos;
      skip_spaces(&pos);
      r.hi = number(&pos);
      skip_spaces(&pos);
      if (pos >= s.size() || (s[pos] != ')' && s[pos] != ']')) bad();
      r.hi_open = s[pos] == ')';
      ++pos;
    } else if (s[0] == '>' || s[0] == '<') {
      const bool lower = s[0] == '>';
      const bool open = !(s.size() > 1 && s[1] == '=');
      pos = open ? 1 : 2;
      skip_spaces(&pos);
      const double v = number(&pos);
      if (lower) {
        r.has_lo = true, r.lo_open = open, r.lo = v;
      } else {
        r.has_hi = true, r.hi_open = open, r.hi = v;
      }
    } else {
      // choices: words separated by '|'
      while (true) {
        skip_spaces(&pos);
        const size_t start = pos;
        while (pos < s.size() && (std::isalnum(static_cast<unsigned char>(s[pos])) ||
                                  s[pos] == '_' || s[pos] == '-' || s[pos] == '.')) {
          ++pos;
        }
        if (pos == start) bad();
        r.choices.push_back(s.substr(start, pos - start));
        skip_spaces(&pos);
        if (pos < s.size() && s[pos] == '|') {
          ++pos;
          continue;
        }
        break;
      }
    }
    skip_spaces(&pos);
    // What follows the range is a note: "(...)" or "; ...".
    if (pos < s.size() && s[pos] != '(' && s[pos] != ';') bad();
    return r;
  }

  bool AdmitsNumber(double v) const {
    if (!std::isfinite(v)) return false;
    if (has_lo && (lo_open ? !(v > lo) : !(v >= lo))) return false;
    if (has_hi && (hi_open ? !(v < hi) : !(v <= hi))) return false;
    if (!choices.empty()) {
      bool found = false;
      for (const std::string& c : choices) found = found || std::strtod(c.c_str(), nullptr) == v;
      if (!found) return false;
    }
    return true;
  }
  bool AdmitsInteger(std::int64_t v) const {
    if (even && v % 2 != 0) return false;
    return AdmitsNumber(static_cast<double>(v));
  }
  bool AdmitsText(const std::string& v) const {
    if (choices.empty()) return true;
    for (const std::string& c : choices) {
      if (c == v) return true;
    }
    return false;
  }
  /// What messages show after "allowed ".
  std::string Allowed() const { return text.empty() ? "finite" : text; }
};

/// Archive that enforces every declared range: throws std::invalid_argument
/// "<prefix><key>: <value>: allowed <range>" at the first value outside its range (nested keys as
/// "section.key", list elements as "key[i].sub").
class ParamChecker {
 public:
  explicit ParamChecker(std::string prefix = "") : prefix_(std::move(prefix)) {}

  template <typename T>
  void Visit(const char* key, T* field, const Param& param = {}) {
    Check(prefix_ + key, *field, param.range);
  }

 private:
  static void Require(bool ok, const std::string& path, const std::string& value, const Range& r) {
    if (!ok) FailValue(path, value, r.Allowed());
  }
  static void Check(const std::string& path, double v, const char* spec) {
    const Range r = Range::Parse(spec);
    if (r.admits_auto && IsAuto(v)) return;
    Require(r.AdmitsNumber(v), path, FormatValue(v), r);
  }
  template <typename I,
            typename = std::enable_if_t<std::is_integral_v<I> && !std::is_same_v<I, bool>>>
  static void Check(const std::string& path, I v, const char* spec) {
    const Range r = Range::Parse(spec);
    if (r.text.empty()) return;
    Require(r.AdmitsInteger(static_cast<std::int64_t>(v)), path, FormatValue(v), r);
  }
  static void Check(const std::string&, bool, const char* spec) { Range::Parse(spec); }
  template <typename E, typename = std::enable_if_t<kIsChoice<E>>, typename = void>
  static void Check(const std::string& path, E v, const char* spec) {
    if (*spec) {
      throw std::logic_error("config: " + path +
                             ": a choice key's range comes from its EnumNames "
                             "table; declare it \"\"");
    }
    if (!NameOf(v)) FailValue(path, ToString(v), ChoicesText<E>());
  }
  static void Check(const std::string& path, const std::string& v, const char* spec) {
    const Range r = Range::Parse(spec);
    Require(r.AdmitsText(v), path, FormatValue(v), r);
  }
  static void Check(const std::string& path, const Eigen::Vector3d& v, const char* spec) {
    const Range r = Range::Parse(spec);
    bool ok = true;
    for (int i = 0; i < 3; ++i) ok = ok && r.AdmitsNumber(v[i]);
    Require(ok, path, FormatValue(v), r);
  }
  static void Check(const std::string& path, const std::vector<double>& v, const char* spec) {
    for (size_t i = 0; i < v.size(); ++i) Check(Index(path, i), v[i], spec);
  }
  static void Check(const std::string& path, const std::vector<std::string>& v, const char* spec) {
    for (size_t i = 0; i < v.size(); ++i) Check(Index(path, i), v[i], spec);
  }
  template <typename T>
  static void Check(const std::string& path, const std::vector<T>& v, const char*) {
    for (size_t i = 0; i < v.size(); ++i) CheckSection(Index(path, i), v[i]);
  }
  template <typename T, typename = std::enable_if_t<std::is_class_v<T>>>
  static void Check(const std::string& path, const T& section, const char*) {
    CheckSection(path, section);
  }
  template <typename T>
  static void CheckSection(const std::string& path, const T& section) {
    T copy = section;  // Serialize is non-const by design (one member for reading and writing)
    ParamChecker sub(path + ".");
    copy.Serialize(&sub);
  }
  static std::string Index(const std::string& path, size_t i) {
    return path + "[" + std::to_string(i) + "]";
  }

  std::string prefix_;
};

/// Enforces every range declared in config.Serialize (keys prefixed with `prefix`).
template <typename T>
void CheckParams(const T& config, const std::string& prefix = "") {
  T copy = config;
  ParamChecker checker(prefix);
  copy.Serialize(&checker);
}

}  // namespace quadloop::config
