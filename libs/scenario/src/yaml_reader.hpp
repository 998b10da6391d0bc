#pragma once
// Strict YAML map reading: every key must be known, every value well-typed and
// finite, and each failure names file:line: field: reason.

#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace visform::scenario::detail {

class MapReader {
 public:
  MapReader(YAML::Node node, std::string field, const std::string* file);

  bool has(const std::string& key) const;
  double number(const std::string& key);                 // required
  double number(const std::string& key, double dflt);    // optional
  double positive(const std::string& key, double dflt);  // optional, > 0
  double nonNegative(const std::string& key, double dflt);
  int integer(const std::string& key);
  int integer(const std::string& key, int dflt);
  bool boolean(const std::string& key, bool dflt);
  std::string text(const std::string& key, const std::string& dflt);
  std::string choice(const std::string& key, const std::string& dflt,
                     const std::vector<std::string>& allowed);
  std::vector<double> numbers(const std::string& key, std::size_t min_len, std::size_t max_len);
  MapReader map(const std::string& key);  // required nested map
  YAML::Node raw(const std::string& key);  // marks key as used
  std::string fieldOf(const std::string& key) const;
  int line() const;
  int lineOf(const std::string& key) const;
  const std::string& field() const { return field_; }
  const std::string& file() const { return *file_; }

  // Throws for every key that was never read (unknown keys are errors).
  void finish() const;
  [[noreturn]] void fail(const std::string& key, const std::string& reason) const;
  [[noreturn]] void failHere(const std::string& reason) const;

 private:
  YAML::Node node_;
  std::string field_;
  const std::string* file_;
  mutable std::set<std::string> used_;
};

[[noreturn]] void failAt(const std::string& file, int line, const std::string& field,
                         const std::string& reason);
double toNumber(const YAML::Node& n, const std::string& file, const std::string& field);

}  // namespace visform::scenario::detail
