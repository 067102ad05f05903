#include "io/toml_fields.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

namespace stochspec {
namespace {

std::string show(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

}  // namespace

toml::table parseExperimentFile(const std::string& file, const std::string& what) {
  // An ifstream opens a folder and reads nothing, which would parse as an empty file.
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw Error(Exit::input, "cannot read " + what + " " + file + ": it is a directory");
  try {
    return toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    if (e.source().begin.line == 0)
      throw Error(Exit::input, "cannot read " + what + " " + file + ": " + std::string(e.description()));
    throw Error(Exit::input, file, long(e.source().begin.line), std::string(e.description()));
  }
}

TomlFields::TomlFields(const toml::table& table, std::string file, std::string where)
    : t_(table), file_(std::move(file)), where_(std::move(where)) {}

long TomlFields::line(const std::string& key) const {
  const toml::node* node = t_.get(key);
  return long(node ? node->source().begin.line : t_.source().begin.line);
}

long TomlFields::tableLine() const { return long(t_.source().begin.line); }

void TomlFields::fail(const std::string& key, const std::string& message) const {
  throw Error(Exit::usage, file_, line(key), message);
}

void TomlFields::failAt(const toml::node& node, const std::string& message) const {
  throw Error(Exit::usage, file_, long(node.source().begin.line), message);
}

void TomlFields::onlyKeys(std::initializer_list<std::string_view> allowed) const {
  // The table iterates in key order; the user wants to hear of the first unknown key in the file.
  const toml::key* first = nullptr;
  const toml::node* firstNode = nullptr;
  for (const auto& [key, node] : t_) {
    if (std::find(allowed.begin(), allowed.end(), key.str()) != allowed.end()) continue;
    if (!first || node.source().begin.line < firstNode->source().begin.line) first = &key, firstNode = &node;
  }
  if (!first) return;
  std::string list;
  for (std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
  const std::string name(first->str());
  const std::string what = firstNode->is_table()             ? "table [" + name + "]"
                           : firstNode->is_array_of_tables() ? "table [[" + name + "]]"
                                                             : "key '" + name + "'";
  fail(name, "unknown " + what + " in " + where_ + " (allowed: " + list + ")");
}

long long TomlFields::integer(const std::string& key, long long fallback) const {
  const toml::node* node = t_.get(key);
  if (!node) return fallback;
  if (!node->is_integer()) fail(key, "'" + key + "' must be an integer");
  return *node->value<std::int64_t>();
}

long long TomlFields::integer(const std::string& key, long long fallback, const IntBound& bound) const {
  const long long v = integer(key, fallback);
  return at(key, [&] { return checked(bound, v, "'" + key + "'"); });
}

double TomlFields::number(const std::string& key, double fallback) const {
  const toml::node* node = t_.get(key);
  if (!node) return fallback;
  if (!node->is_number()) fail(key, "'" + key + "' must be a number");
  const double v = *node->value<double>();
  if (!std::isfinite(v)) fail(key, "'" + key + "' must be finite (got " + show(v) + ")");
  return v;
}

double TomlFields::number(const std::string& key, double fallback, double lo, double hi) const {
  const double v = number(key, fallback);
  if (v < lo || v > hi)
    fail(key, "'" + key + "' must be in [" + show(lo) + ", " + show(hi) + "] (got " + show(v) + ")");
  return v;
}

bool TomlFields::boolean(const std::string& key, bool fallback) const {
  const toml::node* node = t_.get(key);
  if (!node) return fallback;
  if (!node->is_boolean()) fail(key, "'" + key + "' must be true or false");
  return *node->value<bool>();
}

std::string TomlFields::text(const std::string& key, const std::string& fallback) const {
  const toml::node* node = t_.get(key);
  if (!node) return fallback;
  if (!node->is_string()) fail(key, "'" + key + "' must be a string");
  return *node->value<std::string>();
}

std::string TomlFields::fileName(const std::string& key, const std::string& fallback) const {
  const std::string name = text(key, fallback);
  at(key, [&] { checkFileName("'" + key + "'", name); });
  return name;
}

std::vector<double> TomlFields::increasing(const std::string& key) const {
  const std::vector<double> values = array<double>(key);
  if (values.empty()) fail(key, "'" + key + "' must be a non-empty list of numbers");
  for (std::size_t i = 1; i < values.size(); ++i)
    if (values[i] <= values[i - 1]) fail(key, "'" + key + "' must be strictly increasing");
  return values;
}

std::vector<long long> TomlFields::integers(const std::string& key, const IntBound& bound) const {
  std::vector<long long> out;
  for (const toml::node* v : elements(key)) {
    if (!v->is_integer()) failAt(*v, "'" + key + "' must hold integers");
    const long long x = *v->value<std::int64_t>();
    try {
      out.push_back(checked(bound, x, "'" + key + "'"));
    } catch (const Error& e) {
      failAt(*v, e.what());
    }
  }
  return out;
}

const toml::table* TomlFields::table(const std::string& key) const {
  const toml::node* node = t_.get(key);
  if (node && !node->is_table()) fail(key, "'" + key + "' must be a table: write [" + key + "]");
  return node ? node->as_table() : nullptr;
}

std::vector<const toml::node*> TomlFields::elements(const std::string& key) const {
  std::vector<const toml::node*> out;
  const toml::node* node = t_.get(key);
  if (!node) return out;
  const toml::array* a = node->as_array();
  if (!a) fail(key, "'" + key + "' must be an array");
  for (const toml::node& v : *a) out.push_back(&v);
  return out;
}

}  // namespace stochspec
