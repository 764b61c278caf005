#pragma once
// YAML configuration -> typed structs. One YAML per component (config/<name>.yaml), with
// command-line overrides (--set planner.v_max=3). Every key a node reads has a default (the
// current value of the field), a unit and a range; a bad value fails at start with the file
// and key path in the message; keys present in the file but never read are errors too
// (typos are loud).
#include <yaml-cpp/yaml.h>

#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace slider::config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

template <class T>
struct Range {
  T min = std::numeric_limits<T>::lowest();
  T max = std::numeric_limits<T>::max();
};

class Section;

class Config {
 public:
  // Loads `file` (empty path: no file, defaults only) and applies overrides "a.b.c=value".
  static Config load(const std::string& file, const std::vector<std::string>& overrides = {});
  static Config fromString(const std::string& yaml, const std::string& source, const std::vector<std::string>& overrides = {});
  // Loads several files in order (later ones override earlier ones, map by map: a base
  // component file plus scenario files), then applies overrides.
  static Config loadFiles(const std::vector<std::string>& files, const std::vector<std::string>& overrides = {});

  [[nodiscard]] Section root();
  [[nodiscard]] Section section(const std::string& key);
  // Throws ConfigError naming every key present in the document that no one read. With
  // `sections`, only keys under those top-level sections are checked (a scenario file may
  // hold sections of other components).
  void checkAllUsed(const std::vector<std::string>& sections = {}) const;
  [[nodiscard]] const std::string& source() const { return state_->source; }
  // The effective configuration (after overrides) as YAML text, for run reports.
  [[nodiscard]] std::string dump() const;

 private:
  friend class Section;
  struct State {
    std::string source;
    YAML::Node doc;
    std::set<std::string> used;
  };
  std::shared_ptr<State> state_;
};

class Section {
 public:
  Section(std::shared_ptr<Config::State> state, YAML::Node node, std::string path)
      : state_(std::move(state)), node_(std::move(node)), path_(std::move(path)) {}

  [[nodiscard]] Section section(const std::string& key) const;
  [[nodiscard]] bool has(const std::string& key) const;
  [[nodiscard]] const std::string& path() const { return path_; }

  // Reads `key` into `value` if present (else keeps the default), checks the range.
  void get(const std::string& key, double& value, Range<double> r = {}, const char* unit = "") const;
  void get(const std::string& key, float& value, Range<double> r = {}, const char* unit = "") const;
  void get(const std::string& key, int& value, Range<int> r = {}, const char* unit = "") const;
  void get(const std::string& key, std::uint32_t& value, Range<std::uint32_t> r = {}, const char* unit = "") const;
  void get(const std::string& key, std::uint64_t& value, Range<std::uint64_t> r = {}, const char* unit = "") const;
  void get(const std::string& key, bool& value) const;
  void get(const std::string& key, std::string& value) const;
  void get(const std::string& key, std::vector<double>& value, std::size_t size = 0) const;
  void get(const std::string& key, std::vector<std::string>& value) const;
  // A string that must be one of `choices`.
  void getChoice(const std::string& key, std::string& value, const std::vector<std::string>& choices) const;

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const;

 private:
  [[nodiscard]] std::optional<YAML::Node> leaf(const std::string& key) const;
  template <class T, class R>
  void getNumber(const std::string& key, T& value, R r, const char* unit, const char* kind) const;

  std::shared_ptr<Config::State> state_;
  YAML::Node node_;
  std::string path_;
};

inline Section Config::root() { return Section(state_, state_->doc, ""); }
inline Section Config::section(const std::string& key) { return root().section(key); }

}  // namespace slider::config
