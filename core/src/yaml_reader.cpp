#include "swarmform/yaml_reader.hpp"

#include <fmt/format.h>

#include <cmath>
#include <set>

namespace swarmform {

YamlReader::YamlReader(std::string file, std::filesystem::path dir)
    : file_(std::move(file)), dir_(std::move(dir)) {}

YAML::Node YamlReader::load(const std::string& yaml_text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(file, "", fmt::format("not valid YAML: {} (line {})", e.msg, e.mark.line + 1));
  }
  if (!root.IsDefined() || root.IsNull()) throw InputError(file, "", "the file is empty");
  return root;
}

std::string YamlReader::join(const std::string& field, const std::string& key) {
  return field.empty() ? key : field + "." + key;
}

void YamlReader::fail(const std::string& field, const YAML::Node& node,
                      const std::string& problem) const {
  std::string where;
  if (node.IsDefined() && node.Mark().line >= 0)
    where = fmt::format(" (line {})", node.Mark().line + 1);
  throw InputError(file_, field, problem + where);
}

YAML::Node YamlReader::map(const YAML::Node& node, const std::string& field,
                           std::initializer_list<const char*> allowed) const {
  if (!node.IsMap()) fail(field, node, "must be a mapping");
  const std::set<std::string> keys(allowed.begin(), allowed.end());
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (!keys.count(key)) {
      std::string list;
      for (const auto& k : allowed) list += (list.empty() ? "" : ", ") + std::string(k);
      fail(join(field, key), kv.first, "unknown key (expected one of: " + list + ")");
    }
  }
  return node;
}

YAML::Node YamlReader::required(const YAML::Node& parent, const std::string& field,
                                const char* key) const {
  const YAML::Node n = parent[key];
  if (!n.IsDefined() || n.IsNull()) fail(join(field, key), parent, "is required");
  return n;
}

double YamlReader::number(const YAML::Node& n, const std::string& field) const {
  if (!n.IsScalar()) fail(field, n, "must be a number");
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(field, n, fmt::format("must be a number (got '{}')", n.Scalar()));
  }
  if (!std::isfinite(v)) fail(field, n, fmt::format("must be finite (got '{}')", n.Scalar()));
  return v;
}

double YamlReader::positive(const YAML::Node& n, const std::string& field) const {
  const double v = number(n, field);
  if (v <= 0) fail(field, n, fmt::format("must be greater than 0 (got {})", v));
  return v;
}

long long YamlReader::integer(const YAML::Node& n, const std::string& field, long long lo,
                              long long hi) const {
  if (!n.IsScalar()) fail(field, n, "must be an integer");
  long long v = 0;
  try {
    v = n.as<long long>();
  } catch (const YAML::Exception&) {
    fail(field, n, fmt::format("must be an integer (got '{}')", n.Scalar()));
  }
  if (v < lo || v > hi)
    fail(field, n, fmt::format("must be between {} and {} (got {})", lo, hi, v));
  return v;
}

bool YamlReader::boolean(const YAML::Node& n, const std::string& field) const {
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    fail(field, n, "must be true or false");
  }
}

std::string YamlReader::text(const YAML::Node& n, const std::string& field) const {
  if (!n.IsScalar()) fail(field, n, "must be a string");
  return n.Scalar();
}

Vec2 YamlReader::point(const YAML::Node& n, const std::string& field) const {
  if (!n.IsSequence() || n.size() != 2) fail(field, n, "must be a pair [x, y]");
  return {number(n[0], field + "[0]"), number(n[1], field + "[1]")};
}

Points YamlReader::points(const YAML::Node& n, const std::string& field) const {
  if (!n.IsSequence() || n.size() == 0) fail(field, n, "must be a non-empty list of [x, y]");
  Points out;
  for (std::size_t i = 0; i < n.size(); ++i)
    out.push_back(point(n[i], fmt::format("{}[{}]", field, i)));
  return out;
}

std::string YamlReader::path(const std::string& relative) const {
  return (dir_ / relative).lexically_normal().string();
}

}  // namespace swarmform
