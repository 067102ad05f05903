#include "io/toml_fields.h"

#include <cmath>
#include <utility>

namespace stochspec {

toml::table parseExperimentFile(const std::string& file) {
  try {
    return toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    if (e.source().begin.line == 0)
      throw Error(Exit::input, "cannot read experiment " + file + ": " + std::string(e.description()));
    throw Error(Exit::input, file, long(e.source().begin.line), std::string(e.description()));
  }
}

TomlFields::TomlFields(const toml::table& table, std::string file) : t_(table), file_(std::move(file)) {}

long TomlFields::line(const std::string& key) const {
  const toml::node* node = t_.get(key);
  return long(node ? node->source().begin.line : t_.source().begin.line);
}

long TomlFields::tableLine() const { return long(t_.source().begin.line); }

void TomlFields::fail(const std::string& key, const std::string& message) const {
  throw Error(Exit::usage, file_, line(key), message);
}

long long TomlFields::integer(const std::string& key, long long fallback) const {
  const toml::node* node = t_.get(key);
  if (!node) return fallback;
  if (!node->is_integer()) fail(key, "'" + key + "' must be an integer");
  return *node->value<std::int64_t>();
}

double TomlFields::number(const std::string& key, double fallback) const {
  const toml::node* node = t_.get(key);
  if (!node) return fallback;
  if (!node->is_number()) fail(key, "'" + key + "' must be a number");
  return *node->value<double>();
}

std::string TomlFields::text(const std::string& key, const std::string& fallback) const {
  const toml::node* node = t_.get(key);
  if (!node) return fallback;
  if (!node->is_string()) fail(key, "'" + key + "' must be a string");
  return *node->value<std::string>();
}

std::vector<double> TomlFields::increasing(const std::string& key) const {
  const toml::array* array = t_[key].as_array();
  if (!array || array->empty()) fail(key, "'" + key + "' must be a non-empty list of numbers");
  std::vector<double> values;
  for (const toml::node& node : *array) {
    if (!node.is_number()) fail(key, "'" + key + "' must hold numbers only");
    const double v = *node.value<double>();
    if (!std::isfinite(v) || (!values.empty() && v <= values.back()))
      fail(key, "'" + key + "' must be finite and strictly increasing");
    values.push_back(v);
  }
  return values;
}

}  // namespace stochspec
