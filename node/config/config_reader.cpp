#include "node/config/config_reader.hpp"

#include <cmath>
#include <sstream>

#include "core/check.hpp"
#include "core/errors.hpp"

namespace cl {

namespace {

struct Segment {
  std::string key;
  std::optional<std::size_t> index;
};

// "object[2].radius" → {object,2} {radius}
std::vector<Segment> splitPath(std::string_view path) {
  std::vector<Segment> out;
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t dot = path.find('.', start);
    std::string_view part =
        path.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start);
    Segment s;
    const std::size_t bracket = part.find('[');
    if (bracket != std::string_view::npos && part.back() == ']') {
      s.key = std::string(part.substr(0, bracket));
      const std::string digits(part.substr(bracket + 1, part.size() - bracket - 2));
      // At most 9 digits: no config has a billion objects, and std::stoul would throw
      // std::out_of_range past 2^64 (found by tests/fuzz/config_fuzz).
      if (digits.empty() || digits.size() > 9 ||
          digits.find_first_not_of("0123456789") != std::string::npos)
        throw InputError("invalid key path '" + std::string(path) + "'");
      s.index = std::stoul(digits);
    } else {
      s.key = std::string(part);
    }
    if (s.key.empty()) throw InputError("invalid key path '" + std::string(path) + "'");
    out.push_back(std::move(s));
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  return out;
}

std::string typeName(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
    case toml::node_type::time:
    case toml::node_type::date_time:
      return "a date/time";
    default:
      return "nothing";
  }
}

std::string formatNumber(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::optional<double> numberOf(const toml::node& n) {
  if (auto i = n.as_integer()) return static_cast<double>(i->get());
  if (auto f = n.as_floating_point()) return f->get();
  return std::nullopt;
}

}  // namespace

ConfigReader::ConfigReader(const toml::table& root, std::string file)
    : root_(root), file_(std::move(file)) {}

const toml::node* ConfigReader::find(std::string_view path) const {
  const toml::node* node = &root_;
  std::string walked;
  for (const Segment& s : splitPath(path)) {
    const toml::table* table = node->as_table();
    if (table == nullptr) fail(walked, "expected a table, got " + typeName(*node));
    walked += (walked.empty() ? "" : ".") + s.key;
    if (s.index) walked += "[" + std::to_string(*s.index) + "]";
    node = table->get(s.key);
    if (node == nullptr) return nullptr;
    if (s.index) {
      const toml::array* array = node->as_array();
      if (array == nullptr || *s.index >= array->size()) return nullptr;
      node = array->get(*s.index);
    }
  }
  return node;
}

bool ConfigReader::has(std::string_view path) const {
  return find(path) != nullptr;
}

std::string ConfigReader::location(std::string_view path) const {
  // The key itself, or the deepest part of its path that exists.
  const toml::node* node = nullptr;
  const toml::node* at = &root_;
  for (const Segment& s : splitPath(path)) {
    const toml::table* table = at->as_table();
    at = table ? table->get(s.key) : nullptr;
    if (at != nullptr && s.index) {
      const toml::array* array = at->as_array();
      at = array && *s.index < array->size() ? array->get(*s.index) : nullptr;
    }
    if (at == nullptr) break;
    node = at;
  }
  if (node == nullptr || !node->source().path) return file_;
  const auto& src = node->source();
  const std::string& origin = *src.path;
  if (origin.rfind("--set", 0) == 0) return origin;
  return origin + ":" + std::to_string(src.begin.line) + ":" + std::to_string(src.begin.column);
}

void ConfigReader::fail(std::string_view path, std::string_view message) const {
  throw InputError(location(path) + ": " + std::string(path) + ": " + std::string(message));
}

void ConfigReader::markUsed(std::string_view path) {
  std::string p(path);
  while (!p.empty()) {
    used_.insert(p);
    const std::size_t cut = p.find_last_of(".[");
    if (cut == std::string::npos) break;
    p = p.substr(0, cut);
  }
}

void ConfigReader::record(std::string_view path, nlohmann::json value) {
  nlohmann::json* at = &resolved_;
  for (const Segment& s : splitPath(path)) {
    at = &(*at)[s.key];
    if (s.index) at = &(*at)[*s.index];
  }
  *at = std::move(value);
}

std::int64_t ConfigReader::integer(std::string_view path, std::optional<std::int64_t> fallback,
                                   const Range& range) {
  const auto lo = static_cast<std::int64_t>(range.lo), hi = static_cast<std::int64_t>(range.hi);
  markUsed(path);
  std::int64_t value = 0;
  if (const toml::node* n = find(path)) {
    const auto* i = n->as_integer();
    if (i == nullptr) fail(path, "expected an integer, got " + typeName(*n));
    value = i->get();
  } else if (fallback) {
    value = *fallback;
  } else {
    fail(path, "missing required key");
  }
  if (value < lo || value > hi)
    fail(path, std::to_string(value) + " is out of range [" + std::to_string(lo) + ", " +
                   std::to_string(hi) + "]");
  record(path, value);
  return value;
}

double ConfigReader::real(std::string_view path, std::optional<double> fallback,
                          const Range& range) {
  const double lo = range.lo, hi = range.hi;
  const bool loOpen = range.openLow;
  markUsed(path);
  double value = 0;
  if (const toml::node* n = find(path)) {
    const auto number = numberOf(*n);
    if (!number) fail(path, "expected a number, got " + typeName(*n));
    value = *number;
  } else if (fallback) {
    value = *fallback;
  } else {
    fail(path, "missing required key");
  }
  if (!std::isfinite(value)) fail(path, "expected a finite number, got " + formatNumber(value));
  if (value < lo || value > hi || (loOpen && value == lo))
    fail(path, formatNumber(value) + " is out of range " + (loOpen ? "(" : "[") + formatNumber(lo) +
                   ", " + formatNumber(hi) + "]");
  record(path, value);
  return value;
}

bool ConfigReader::boolean(std::string_view path, std::optional<bool> fallback) {
  markUsed(path);
  bool value = false;
  if (const toml::node* n = find(path)) {
    const auto* b = n->as_boolean();
    if (b == nullptr) fail(path, "expected a boolean, got " + typeName(*n));
    value = b->get();
  } else if (fallback) {
    value = *fallback;
  } else {
    fail(path, "missing required key");
  }
  record(path, value);
  return value;
}

std::string ConfigReader::string(std::string_view path, std::optional<std::string> fallback,
                                 const std::vector<std::string>& choices) {
  markUsed(path);
  std::string value;
  if (const toml::node* n = find(path)) {
    const auto* s = n->as_string();
    if (s == nullptr) fail(path, "expected a string, got " + typeName(*n));
    value = s->get();
  } else if (fallback) {
    value = *fallback;
  } else {
    fail(path, "missing required key");
  }
  if (!choices.empty() && std::find(choices.begin(), choices.end(), value) == choices.end()) {
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "'" : ", '") + c + "'";
    fail(path, "'" + value + "' is not one of " + list);
  }
  record(path, value);
  return value;
}

glm::vec3 ConfigReader::vec3(std::string_view path, std::optional<glm::vec3> fallback,
                             const Range& range) {
  CL_CHECK(!range.openLow);  // an open end is scalarOrVec3's
  const auto lo = static_cast<float>(range.lo), hi = static_cast<float>(range.hi);
  markUsed(path);
  glm::dvec3 value(0.0);
  if (const toml::node* n = find(path)) {
    const toml::array* a = n->as_array();
    if (a == nullptr || a->size() != 3)
      fail(path, "expected an array of 3 numbers, got " +
                     (a ? "an array of " + std::to_string(a->size()) : typeName(*n)));
    for (std::size_t i = 0; i < 3; ++i) {
      const auto number = numberOf(*a->get(i));
      if (!number)
        fail(path, "element " + std::to_string(i) + " is " + typeName(*a->get(i)) +
                       ", expected a number");
      value[static_cast<int>(i)] = *number;
    }
  } else if (fallback) {
    value = glm::dvec3(*fallback);
  } else {
    fail(path, "missing required key");
  }
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(value[i]))
      fail(path, "element " + std::to_string(i) + " is not a finite number");
    if (value[i] < lo || value[i] > hi)
      fail(path, "element " + std::to_string(i) + " = " + formatNumber(value[i]) +
                     " is out of range [" + formatNumber(lo) + ", " + formatNumber(hi) + "]");
  }
  record(path, {value.x, value.y, value.z});
  return glm::vec3(value);
}

glm::vec3 ConfigReader::scalarOrVec3(std::string_view path, glm::vec3 fallback,
                                     const Range& range) {
  const auto lo = static_cast<float>(range.lo);
  const bool loOpen = range.openLow;
  glm::vec3 value = fallback;
  if (const toml::node* n = find(path); n != nullptr && !n->is_array()) {
    value = glm::vec3(static_cast<float>(real(path, std::nullopt, range)));
  } else {
    value = vec3(path, fallback, {range.lo, range.hi});
    for (int i = 0; i < 3 && loOpen; ++i)
      if (value[i] == lo)
        fail(path, "element " + std::to_string(i) + " must be > " + formatNumber(lo));
  }
  record(path, {value.x, value.y, value.z});
  return value;
}

std::vector<std::int64_t> ConfigReader::integers(std::string_view path,
                                                 std::vector<std::int64_t> fallback,
                                                 const Range& range) {
  const auto lo = static_cast<std::int64_t>(range.lo), hi = static_cast<std::int64_t>(range.hi);
  markUsed(path);
  std::vector<std::int64_t> values = std::move(fallback);
  if (const toml::node* n = find(path)) {
    const toml::array* a = n->as_array();
    if (a == nullptr) fail(path, "expected an array of integers, got " + typeName(*n));
    values.clear();
    for (std::size_t i = 0; i < a->size(); ++i) {
      const auto* v = a->get(i)->as_integer();
      if (v == nullptr)
        fail(path, "element " + std::to_string(i) + " is " + typeName(*a->get(i)) +
                       ", expected an integer");
      if (v->get() < lo || v->get() > hi)
        fail(path, "element " + std::to_string(i) + " = " + std::to_string(v->get()) +
                       " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
      values.push_back(v->get());
    }
  }
  record(path, values);
  return values;
}

std::size_t ConfigReader::tableCount(std::string_view path) {
  markUsed(path);
  const toml::node* n = find(path);
  if (n == nullptr) return 0;
  const toml::array* a = n->as_array();
  if (a == nullptr || !a->is_array_of_tables())
    fail(path, "expected an array of tables ([[" + std::string(path) + "]]), got " + typeName(*n));
  return a->size();
}

void ConfigReader::checkUnknown(const toml::node& node, const std::string& path) const {
  if (const toml::table* t = node.as_table()) {
    for (const auto& [key, child] : *t) {
      const std::string childPath =
          path.empty() ? std::string(key.str()) : path + "." + std::string(key.str());
      if (!used_.contains(childPath)) {
        // Point at the key itself (the value's position is where type errors point).
        const auto& src = key.source();
        if (src.path && src.path->rfind("--set", 0) != 0)
          throw InputError::at(*src.path, static_cast<int>(src.begin.line),
                               static_cast<int>(src.begin.column), childPath, "unknown key");
        fail(childPath, "unknown key");
      }
      checkUnknown(child, childPath);
    }
  } else if (const toml::array* a = node.as_array(); a != nullptr && a->is_array_of_tables()) {
    for (std::size_t i = 0; i < a->size(); ++i)
      checkUnknown(*a->get(i), path + "[" + std::to_string(i) + "]");
  }
}

void ConfigReader::rejectUnknownKeys() const {
  checkUnknown(root_, "");
}

void applyOverride(toml::table& root, std::string_view assignment) {
  const std::string origin = "--set " + std::string(assignment);
  const std::size_t eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0) throw InputError(origin + ": expected key=value");
  auto trim = [](std::string_view v) {
    const auto first = v.find_first_not_of(" \t");
    if (first == std::string_view::npos) return std::string_view();
    return v.substr(first, v.find_last_not_of(" \t") - first + 1);
  };
  const std::string_view path = trim(assignment.substr(0, eq));
  const std::string text(trim(assignment.substr(eq + 1)));
  if (path.empty()) throw InputError(origin + ": expected key=value");
  if (text.empty()) throw InputError(origin + ": empty value");

  // The value as TOML; a bare word that is not TOML is taken as a string (file names).
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + text, origin);
  } catch (const toml::parse_error& e) {
    const char first = text.front();
    if (first == '[' || first == '{' || first == '"' || first == '\'')
      throw InputError(origin + ": invalid TOML value: " + std::string(e.description()));
    std::string quoted;
    for (char c : text) {
      if (c == '\\' || c == '"') quoted += '\\';
      quoted += c;
    }
    try {
      parsed = toml::parse("v = \"" + quoted + "\"", origin);
    } catch (const toml::parse_error& e2) {
      throw InputError(origin + ": invalid value: " + std::string(e2.description()));
    }
  }
  toml::node* value = parsed.get("v");

  std::vector<Segment> segments;
  try {
    segments = splitPath(path);
  } catch (const InputError&) {
    throw InputError(origin + ": invalid key path '" + std::string(path) + "'");
  }
  toml::table* table = &root;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const Segment& s = segments[i];
    const bool last = i + 1 == segments.size();
    if (last && !s.index) {
      table->insert_or_assign(s.key, std::move(*value));
      return;
    }
    toml::node* next = table->get(s.key);
    if (s.index) {
      toml::array* array = next ? next->as_array() : nullptr;
      if (array == nullptr || *s.index >= array->size())
        throw InputError(origin + ": " + s.key + "[" + std::to_string(*s.index) +
                         "] does not exist in the config");
      if (last) {
        array->replace(array->begin() + static_cast<std::ptrdiff_t>(*s.index), std::move(*value));
        return;
      }
      next = array->get(*s.index);
    } else if (next == nullptr) {
      next = &table->insert_or_assign(s.key, toml::table{}).first->second;
    }
    table = next->as_table();
    if (table == nullptr)
      throw InputError(origin + ": '" + s.key + "' is not a table in the config");
  }
}

}  // namespace cl
