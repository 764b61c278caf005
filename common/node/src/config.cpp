#include "slider/node/config.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace slider::config {
namespace {

std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

void collectLeaves(const YAML::Node& n, const std::string& path, std::vector<std::string>& out) {
  if (n.IsMap()) {
    for (const auto& kv : n) collectLeaves(kv.second, join(path, kv.first.as<std::string>()), out);
  } else if (!path.empty()) {
    out.push_back(path);
  }
}

void applyOverride(YAML::Node doc, const std::string& source, const std::string& ov) {
  const auto eq = ov.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError(source + ": --set '" + ov + "': expected key.path=value");
  const std::string key = ov.substr(0, eq);
  const std::string text = ov.substr(eq + 1);
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ": --set " + key + ": cannot parse value '" + text + "': " + e.msg);
  }
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string p; std::getline(ss, p, '.');) {
    if (p.empty()) throw ConfigError(source + ": --set '" + ov + "': empty key component");
    parts.push_back(p);
  }
  // yaml-cpp node handles are references: walk with fresh handles per level.
  std::vector<YAML::Node> chain{doc};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = chain.back()[parts[i]];
    if (next.IsDefined() && !next.IsMap() && !next.IsNull())
      throw ConfigError(source + ": --set " + key + ": '" + parts[i] + "' is not a section");
    chain.push_back(next);
  }
  chain.back()[parts.back()] = value;
}

void merge(YAML::Node dst, const YAML::Node& src) {
  for (const auto& kv : src) {
    const std::string key = kv.first.as<std::string>();
    YAML::Node d = dst[key];
    if (kv.second.IsMap() && d.IsDefined() && d.IsMap()) merge(d, kv.second);
    else dst[key] = YAML::Clone(kv.second);
  }
}

}  // namespace

Config Config::loadFiles(const std::vector<std::string>& files, const std::vector<std::string>& overrides) {
  if (files.empty()) return fromString("", "<defaults>", overrides);
  Config base = load(files.front());
  std::string source = files.front();
  for (std::size_t i = 1; i < files.size(); ++i) {
    Config next = load(files[i]);
    merge(base.state_->doc, next.state_->doc);
    source += " + " + files[i];
  }
  base.state_->source = source;
  for (const auto& ov : overrides) applyOverride(base.state_->doc, source, ov);
  return base;
}

Config Config::fromString(const std::string& yaml, const std::string& source, const std::vector<std::string>& overrides) {
  Config c;
  c.state_ = std::make_shared<State>();
  c.state_->source = source;
  try {
    c.state_->doc = yaml.empty() ? YAML::Node(YAML::NodeType::Map) : YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  if (c.state_->doc.IsNull()) c.state_->doc = YAML::Node(YAML::NodeType::Map);
  if (!c.state_->doc.IsMap()) throw ConfigError(source + ": the top level must be a mapping of keys");
  for (const auto& ov : overrides) applyOverride(c.state_->doc, source, ov);
  return c;
}

Config Config::load(const std::string& file, const std::vector<std::string>& overrides) {
  if (file.empty()) return fromString("", "<defaults>", overrides);
  std::ifstream in(file);
  if (!in) throw ConfigError(file + ": cannot open config file");
  std::stringstream ss;
  ss << in.rdbuf();
  return fromString(ss.str(), file, overrides);
}

void Config::checkAllUsed(const std::vector<std::string>& sections) const {
  std::vector<std::string> leaves;
  collectLeaves(state_->doc, "", leaves);
  std::string unknown;
  for (const auto& l : leaves) {
    if (!sections.empty()) {
      const std::string top = l.substr(0, l.find('.'));
      if (std::find(sections.begin(), sections.end(), top) == sections.end()) continue;
    }
    if (!state_->used.count(l)) unknown += (unknown.empty() ? "" : ", ") + l;
  }
  if (!unknown.empty()) throw ConfigError(state_->source + ": unknown key(s): " + unknown);
}

std::string Config::dump() const {
  YAML::Emitter e;
  e << state_->doc;
  return e.c_str();
}

Section Section::section(const std::string& key) const {
  const std::string p = join(path_, key);
  // Never assign to the handle operator[] returns for a missing key (a zombie node).
  const YAML::Node n = node_.IsMap() ? YAML::Node(node_[key]) : YAML::Node();
  if (n.IsDefined() && !n.IsNull() && !n.IsMap()) fail(key, "expected a section (mapping)");
  if (!n.IsDefined() || n.IsNull()) {
    state_->used.insert(p);  // an absent or empty section counts as read
    return Section(state_, YAML::Node(YAML::NodeType::Map), p);
  }
  return Section(state_, n, p);
}

bool Section::has(const std::string& key) const { return node_.IsMap() && node_[key].IsDefined(); }

void Section::fail(const std::string& key, const std::string& problem) const {
  throw ConfigError(state_->source + ": " + join(path_, key) + ": " + problem);
}

std::optional<YAML::Node> Section::leaf(const std::string& key) const {
  if (!node_.IsMap()) return std::nullopt;
  YAML::Node n = node_[key];
  state_->used.insert(join(path_, key));
  if (!n.IsDefined() || n.IsNull()) return std::nullopt;
  return n;
}

template <class T, class R>
void Section::getNumber(const std::string& key, T& value, R r, const char* unit, const char* kind) const {
  auto n = leaf(key);
  if (!n) return;
  if (!n->IsScalar()) fail(key, std::string("expected ") + kind);
  T v{};
  try {
    v = n->as<T>();
  } catch (const YAML::Exception&) {
    fail(key, std::string("expected ") + kind + ", got '" + n->Scalar() + "'");
  }
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(v)) fail(key, "must be finite");
  }
  if (v < static_cast<T>(r.min) || v > static_cast<T>(r.max)) {
    std::ostringstream os;
    os << n->Scalar() << " is out of range [" << r.min << ", " << r.max << "]" << (unit && *unit ? " " : "") << unit;
    fail(key, os.str());
  }
  value = v;
}

void Section::get(const std::string& key, double& value, Range<double> r, const char* unit) const {
  getNumber(key, value, r, unit, "a number");
}
void Section::get(const std::string& key, float& value, Range<double> r, const char* unit) const {
  double v = value;
  getNumber(key, v, r, unit, "a number");
  value = static_cast<float>(v);
}
void Section::get(const std::string& key, int& value, Range<int> r, const char* unit) const {
  getNumber(key, value, r, unit, "an integer");
}
void Section::get(const std::string& key, std::uint32_t& value, Range<std::uint32_t> r, const char* unit) const {
  long long v = value;
  getNumber(key, v, Range<long long>{static_cast<long long>(r.min), static_cast<long long>(r.max)}, unit, "an integer >= 0");
  value = static_cast<std::uint32_t>(v);
}
void Section::get(const std::string& key, std::uint64_t& value, Range<std::uint64_t> r, const char* unit) const {
  getNumber(key, value, r, unit, "an integer >= 0");
}
void Section::get(const std::string& key, bool& value) const {
  auto n = leaf(key);
  if (!n) return;
  try {
    value = n->as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, "expected true/false, got '" + (n->IsScalar() ? n->Scalar() : std::string("<non-scalar>")) + "'");
  }
}
void Section::get(const std::string& key, std::string& value) const {
  auto n = leaf(key);
  if (!n) return;
  if (!n->IsScalar()) fail(key, "expected a string");
  value = n->Scalar();
}
void Section::get(const std::string& key, std::vector<double>& value, std::size_t size) const {
  auto n = leaf(key);
  if (!n) return;
  if (!n->IsSequence()) fail(key, "expected a list of numbers");
  std::vector<double> v;
  for (const auto& e : *n) {
    try {
      v.push_back(e.as<double>());
    } catch (const YAML::Exception&) {
      fail(key, "expected a list of numbers");
    }
    if (!std::isfinite(v.back())) fail(key, "must be finite");
  }
  if (size && v.size() != size) fail(key, "expected " + std::to_string(size) + " numbers, got " + std::to_string(v.size()));
  value = v;
}
void Section::get(const std::string& key, std::vector<std::string>& value) const {
  auto n = leaf(key);
  if (!n) return;
  if (!n->IsSequence()) fail(key, "expected a list of strings");
  std::vector<std::string> v;
  for (const auto& e : *n) {
    if (!e.IsScalar()) fail(key, "expected a list of strings");
    v.push_back(e.Scalar());
  }
  value = v;
}
void Section::getChoice(const std::string& key, std::string& value, const std::vector<std::string>& choices) const {
  std::string v = value;
  get(key, v);
  for (const auto& c : choices)
    if (c == v) { value = v; return; }
  std::string all;
  for (const auto& c : choices) all += (all.empty() ? "" : ", ") + c;
  fail(key, "'" + v + "' is not one of: " + all);
}

}  // namespace slider::config
