#include "yaml_reader.hpp"

#include <cmath>
#include <map>

#include "visform/core/error.hpp"

namespace visform::scenario::detail {

void failAt(const std::string& file, int line, const std::string& field,
            const std::string& reason) {
  throw core::InputError(file + ":" + std::to_string(line) + ": " + field + ": " + reason);
}

double toNumber(const YAML::Node& n, const std::string& file, const std::string& field) {
  const int line = n.Mark().line + 1;
  if (!n.IsScalar()) failAt(file, line, field, "expected a number");
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    failAt(file, line, field, "expected a number, got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(v)) failAt(file, line, field, "must be a finite number, got " + n.Scalar());
  return v;
}

MapReader::MapReader(YAML::Node node, std::string field, const std::string* file)
    : node_(std::move(node)), field_(std::move(field)), file_(file) {
  if (!node_.IsMap()) failHere("expected a map of key: value");
  // The YAML spec makes a mapping's keys unique, yaml-cpp keeps both entries
  // and looks up the first: a key given twice would silently lose a value.
  std::map<std::string, int> first_line;
  for (const auto& kv : node_) {
    const int at = kv.first.Mark().line + 1;
    if (!kv.first.IsScalar() || kv.first.Scalar().empty())
      failAt(*file_, at, field_.empty() ? "<top>" : field_,
             "a key must be a plain name (found an empty, null or compound key)");
    const auto [it, fresh] = first_line.emplace(kv.first.Scalar(), at);
    if (!fresh)
      failAt(*file_, at, fieldOf(kv.first.Scalar()),
             "given twice in one mapping (first at line " + std::to_string(it->second) + ")");
  }
}

int MapReader::line() const { return node_.Mark().line + 1; }

int MapReader::lineOf(const std::string& key) const {
  const YAML::Node n = node_[key];
  return n ? n.Mark().line + 1 : line();
}

std::string MapReader::fieldOf(const std::string& key) const {
  return field_.empty() ? key : field_ + "." + key;
}

void MapReader::fail(const std::string& key, const std::string& reason) const {
  failAt(*file_, lineOf(key), fieldOf(key), reason);
}

void MapReader::failHere(const std::string& reason) const {
  failAt(*file_, line(), field_.empty() ? "<top>" : field_, reason);
}

bool MapReader::has(const std::string& key) const {
  return static_cast<bool>(node_[key]) && !node_[key].IsNull();
}

YAML::Node MapReader::raw(const std::string& key) {
  used_.insert(key);
  return node_[key];
}

double MapReader::number(const std::string& key) {
  if (!has(key)) fail(key, "missing (required)");
  return toNumber(raw(key), *file_, fieldOf(key));
}

double MapReader::number(const std::string& key, double dflt) {
  used_.insert(key);
  return has(key) ? number(key) : dflt;
}

double MapReader::positive(const std::string& key, double dflt) {
  const double v = number(key, dflt);
  if (!(v > 0)) fail(key, "must be > 0, got " + std::to_string(v));
  return v;
}

double MapReader::nonNegative(const std::string& key, double dflt) {
  const double v = number(key, dflt);
  if (v < 0) fail(key, "must be >= 0, got " + std::to_string(v));
  return v;
}

int MapReader::integer(const std::string& key) {
  const double v = number(key);
  if (v != std::floor(v) || std::abs(v) > 1e9) fail(key, "expected an integer");
  return static_cast<int>(v);
}

int MapReader::integer(const std::string& key, int dflt) {
  used_.insert(key);
  return has(key) ? integer(key) : dflt;
}

bool MapReader::boolean(const std::string& key, bool dflt) {
  used_.insert(key);
  if (!has(key)) return dflt;
  try {
    return node_[key].as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, "expected true or false");
  }
}

std::string MapReader::text(const std::string& key, const std::string& dflt) {
  used_.insert(key);
  if (!has(key)) return dflt;
  if (!node_[key].IsScalar()) fail(key, "expected a string");
  return node_[key].Scalar();
}

std::string MapReader::choice(const std::string& key, const std::string& dflt,
                              const std::vector<std::string>& allowed) {
  const std::string v = text(key, dflt);
  for (const auto& a : allowed)
    if (a == v) return v;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  fail(key, "'" + v + "' is not one of " + list);
}

std::vector<double> MapReader::numbers(const std::string& key, std::size_t min_len,
                                       std::size_t max_len) {
  if (!has(key)) fail(key, "missing (required)");
  const YAML::Node n = raw(key);
  if (!n.IsSequence()) fail(key, "expected a list of numbers [a, b, ...]");
  if (n.size() < min_len || n.size() > max_len)
    fail(key, min_len == max_len ? "expected " + std::to_string(min_len) + " numbers"
                                 : "expected " + std::to_string(min_len) + " to " +
                                       std::to_string(max_len) + " numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i)
    out.push_back(toNumber(n[i], *file_, fieldOf(key) + "[" + std::to_string(i) + "]"));
  return out;
}

MapReader MapReader::map(const std::string& key) {
  if (!has(key)) fail(key, "missing (required)");
  return MapReader(raw(key), fieldOf(key), file_);
}

void MapReader::finish() const {
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (!used_.count(k))
      failAt(*file_, it->first.Mark().line + 1, fieldOf(k), "unknown key");
  }
}

}  // namespace visform::scenario::detail
