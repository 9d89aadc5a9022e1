// The one YAML reader of the input files (scenarios, launch plans): every failure is an
// InputError naming the file, the field path and, where the node has one, its line.
#pragma once

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <initializer_list>
#include <string>

#include "swarmform/error.hpp"
#include "swarmform/geometry.hpp"
#include "swarmform/run_spec.hpp"

namespace swarmform {

class YamlReader {
 public:
  // dir: the folder that relative file names in the document are read from.
  YamlReader(std::string file, std::filesystem::path dir);

  // The root of the document in yaml_text; InputError if it is not YAML or is empty.
  static YAML::Node load(const std::string& yaml_text, const std::string& file);

  // "a.b" from "a" and "b"; "b" from "" and "b".
  static std::string join(const std::string& field, const std::string& key);

  [[noreturn]] void fail(const std::string& field, const YAML::Node& node,
                         const std::string& problem) const;

  // node, if it is a mapping whose keys are all in allowed.
  YAML::Node map(const YAML::Node& node, const std::string& field,
                 std::initializer_list<const char*> allowed) const;
  // parent[key], which must be there and not null.
  YAML::Node required(const YAML::Node& parent, const std::string& field, const char* key) const;

  double number(const YAML::Node& n, const std::string& field) const;
  double positive(const YAML::Node& n, const std::string& field) const;
  long long integer(const YAML::Node& n, const std::string& field, long long lo,
                    long long hi) const;
  bool boolean(const YAML::Node& n, const std::string& field) const;
  std::string text(const YAML::Node& n, const std::string& field) const;
  Vec2 point(const YAML::Node& n, const std::string& field) const;
  Points points(const YAML::Node& n, const std::string& field) const;

  // One of an enum's names (run_spec.hpp): "'x': use a or b (line N)" if not.
  template <class E>
  E choice(const YAML::Node& n, const std::string& field) const {
    const std::string name = text(n, field);
    try {
      return parse_enum<E>(name, file_, field);
    } catch (const InputError& e) {
      fail(field, n, e.problem());
    }
  }

  // relative, read from the document's folder.
  std::string path(const std::string& relative) const;
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::filesystem::path dir_;
};

}  // namespace swarmform
