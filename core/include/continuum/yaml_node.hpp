// Strict, position-aware reading of YAML config files (yaml-cpp underneath).
// Every error names the file, the line and column (where yaml-cpp has them),
// the key path, and what is wrong; tools turn ConfigError into exit status 2.
#pragma once

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace continuum::yaml {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Shared facts about the document a node came from.
struct Source {
  std::string file;                    ///< path as given by the user
  std::vector<std::string> overrides;  ///< key paths replaced by --set
};

/// A YAML node that knows where it is: file, key path, line and column.
class Node {
 public:
  Node(YAML::Node node, std::shared_ptr<const Source> src, std::string path);

  const std::string& path() const { return path_; }
  const YAML::Node& raw() const { return node_; }
  const Source& source() const { return *src_; }

  bool is_map() const { return node_.IsMap(); }
  bool is_sequence() const { return node_.IsSequence(); }
  std::size_t size() const { return node_.size(); }

  bool has(const std::string& key) const;
  /// Child that must exist ("missing key" otherwise). Requires a map.
  Node operator[](const std::string& key) const;
  std::optional<Node> optional(const std::string& key) const;
  /// Element of a sequence.
  Node at(std::size_t i) const;
  /// All children of a sequence, or the values of a map in file order.
  std::vector<Node> items() const;
  /// Map keys in file order.
  std::vector<std::string> keys() const;

  /// Fails on any key not in `allowed` ("unknown key 'x' (allowed: ...)").
  void allow_keys(std::initializer_list<const char*> allowed) const;
  void expect_map() const;
  void expect_sequence() const;

  template <class T>
  T as() const;
  template <class T>
  T get(const std::string& key, const T& fallback) const {
    auto c = optional(key);
    return c ? c->template as<T>() : fallback;
  }
  template <class T>
  T required(const std::string& key) const {
    return (*this)[key].template as<T>();
  }

  /// "file:line:col: path: what" (with "(set by --set ...)" for overridden keys).
  [[noreturn]] void fail(const std::string& what) const;
  std::string where() const;

 private:
  YAML::Node node_;
  std::shared_ptr<const Source> src_;
  std::string path_;
};

template <>
double Node::as<double>() const;
template <>
int Node::as<int>() const;
template <>
std::uint64_t Node::as<std::uint64_t>() const;
template <>
bool Node::as<bool>() const;
template <>
std::string Node::as<std::string>() const;
template <>
std::vector<double> Node::as<std::vector<double>>() const;

/// Parses one `--set key.path=value` override. The value is read as YAML, so
/// numbers, booleans, strings and flow lists ("[1, 2]") all work. Path segments
/// that are whole numbers index sequences ("agents.0.position").
struct Override {
  std::vector<std::string> path;
  std::string key_path;
  YAML::Node value;
};
Override parse_override(const std::string& text);

/// Loads a file and applies overrides in order. Throws ConfigError for an
/// unreadable file, YAML syntax errors (with line/column) or a bad override.
Node load_file(const std::string& file, const std::vector<std::string>& overrides = {});
/// Same, from text (tests, fuzzing); `name` stands in for the file name.
Node load_string(const std::string& text, const std::string& name,
                 const std::vector<std::string>& overrides = {});

}  // namespace continuum::yaml
