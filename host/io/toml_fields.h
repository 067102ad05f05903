// The one validation layer for experiment and scene files (TOML): every value is type checked (a string where
// an integer belongs is an error, not the default), integers are range checked before they are narrowed,
// numbers must be finite, unknown keys are errors, and every message names the file and line (Exit::usage).
// Command-line values go through the same bounds (common/limits.h).
#pragma once

#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "common/error.h"
#include "common/limits.h"

namespace stochspec {

// Parses `file` (`what` names it in messages: "experiment", "scene"); an unreadable file or a folder is "cannot
// read experiment FILE: …", a syntax error (duplicate keys included) "FILE:LINE: …" (both Exit::input).
toml::table parseExperimentFile(const std::string& file, const std::string& what = "experiment");

// Reads fields of one TOML table, naming the file and line of whatever is wrong (Exit::usage).
class TomlFields {
 public:
  // `where` names the table in messages about unknown keys ("the experiment", "[plot]").
  TomlFields(const toml::table& table, std::string file, std::string where = "the file");

  // The line of `key`, or of the table where `key` is absent.
  long line(const std::string& key) const;
  // The line of the table itself.
  long tableLine() const;
  bool has(const std::string& key) const { return t_.contains(key); }
  const std::string& file() const { return file_; }
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

  // Runs `check` and reports an Error it throws (one without a file:line of its own) at the line of `key`.
  template <class F>
  auto at(const std::string& key, F&& check) const -> decltype(check()) {
    try {
      return check();
    } catch (const Error& e) {
      if (std::string(e.what()).rfind(file_ + ":", 0) == 0) throw;
      throw Error(e.code(), file_, line(key), e.what());
    }
  }

  // Catches typos: a misspelt optional key would otherwise be silently ignored.
  void onlyKeys(std::initializer_list<std::string_view> allowed) const;

  long long integer(const std::string& key, long long fallback) const;
  // An integer in `bound`, checked before the caller narrows it.
  long long integer(const std::string& key, long long fallback, const IntBound& bound) const;
  // Finite.
  double number(const std::string& key, double fallback) const;
  // Finite and in [lo, hi].
  double number(const std::string& key, double fallback, double lo, double hi) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string text(const std::string& key, const std::string& fallback) const;
  // A string that is a plain file name (checkFileName): names become output folders and files.
  std::string fileName(const std::string& key, const std::string& fallback) const;
  // A non-empty, strictly increasing list of finite numbers.
  std::vector<double> increasing(const std::string& key) const;
  // An optional list of integers in `bound` (empty when absent).
  std::vector<long long> integers(const std::string& key, const IntBound& bound) const;
  // An optional table (null when absent); anything else under `key` is an error.
  const toml::table* table(const std::string& key) const;

  // An optional array of strings or finite numbers (empty when absent); errors name the line of the offending
  // value.
  template <class T>
  std::vector<T> array(const std::string& key) const {
    static_assert(std::is_same_v<T, std::string> || std::is_same_v<T, double>);
    std::vector<T> out;
    for (const toml::node* v : elements(key)) {
      if constexpr (std::is_same_v<T, std::string>) {
        if (!v->is_string()) failAt(*v, "'" + key + "' must hold strings");
        out.push_back(*v->value<std::string>());
      } else {
        if (!v->is_number() || !std::isfinite(*v->value<double>()))
          failAt(*v, "'" + key + "' must hold finite numbers");
        out.push_back(*v->value<double>());
      }
    }
    return out;
  }

 private:
  std::vector<const toml::node*> elements(const std::string& key) const;
  [[noreturn]] void failAt(const toml::node& node, const std::string& message) const;

  const toml::table& t_;
  std::string file_, where_;
};

}  // namespace stochspec
