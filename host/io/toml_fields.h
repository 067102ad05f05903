// Reading experiment files (TOML): parse errors and wrong fields are reported as `file:line: message`.
#pragma once

#include <toml++/toml.h>

#include <string>
#include <type_traits>
#include <vector>

#include "common/error.h"

namespace stochspec {

// Parses `file`; an unreadable file is "cannot read experiment FILE: …", a syntax error "FILE:LINE: …" (both
// Exit::input).
toml::table parseExperimentFile(const std::string& file);

// Reads fields of one TOML table, naming the file and line of whatever is wrong (Exit::usage).
class TomlFields {
 public:
  TomlFields(const toml::table& table, std::string file);

  // The line of `key`, or of the table where `key` is absent.
  long line(const std::string& key) const;
  // The line of the table itself.
  long tableLine() const;
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

  long long integer(const std::string& key, long long fallback) const;
  double number(const std::string& key, double fallback) const;
  std::string text(const std::string& key, const std::string& fallback) const;
  // A non-empty, strictly increasing list of finite numbers.
  std::vector<double> increasing(const std::string& key) const;

  // An optional array of strings or numbers (empty when absent); errors name the line of the offending value.
  template <class T>
  std::vector<T> array(const std::string& key) const {
    std::vector<T> out;
    const toml::node* node = t_.get(key);
    if (!node) return out;
    const toml::array* a = node->as_array();
    if (!a) throw Error(Exit::usage, file_, long(node->source().begin.line), "'" + key + "' must be an array");
    for (const toml::node& v : *a) {
      if constexpr (std::is_same_v<T, std::string>) {
        if (auto s = v.value<std::string>())
          out.push_back(*s);
        else
          throw Error(Exit::usage, file_, long(v.source().begin.line), "'" + key + "' must hold strings");
      } else {
        if (auto x = v.value<T>())
          out.push_back(*x);
        else
          throw Error(Exit::usage, file_, long(v.source().begin.line), "'" + key + "' must hold numbers");
      }
    }
    return out;
  }

 private:
  const toml::table& t_;
  std::string file_;
};

}  // namespace stochspec
