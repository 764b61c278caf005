#pragma once
// Minimal JSON emitter and syntax checker for the run report. The core may not link
// nlohmann_json (cores stay dependency-light, see cmake/SliderHelpers.cmake), so the report
// is written with this small streaming writer. Non-finite numbers are written as null.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace slider::ground_station {

class JsonWriter {
 public:
  explicit JsonWriter(int indent = 1) : indent_(indent) {}

  JsonWriter& beginObject();
  JsonWriter& endObject();
  JsonWriter& beginArray();
  JsonWriter& endArray();
  // Object member key; must be followed by exactly one value / begin*.
  JsonWriter& key(std::string_view k);

  JsonWriter& value(double v);           // NaN / inf -> null
  JsonWriter& value(std::int64_t v);
  JsonWriter& value(std::uint64_t v);
  JsonWriter& value(int v) { return value(static_cast<std::int64_t>(v)); }
  JsonWriter& value(unsigned v) { return value(static_cast<std::uint64_t>(v)); }
  JsonWriter& value(bool v);
  JsonWriter& value(std::string_view v);
  JsonWriter& value(const char* v) { return value(std::string_view(v)); }
  JsonWriter& null();
  // Inserts already-serialised JSON text (checked with jsonSyntaxError first; throws
  // std::invalid_argument when it is not valid JSON).
  JsonWriter& raw(std::string_view json_text);

  template <class T>
  JsonWriter& field(std::string_view k, const T& v) { key(k); return value(v); }

  // The document; throws std::logic_error when objects/arrays are still open.
  [[nodiscard]] const std::string& str() const;

  static std::string escape(std::string_view s);

 private:
  void beforeValue();
  void newline();
  struct Level { bool is_object; bool empty; };
  std::string out_;
  std::vector<Level> stack_;
  bool after_key_ = false;
  int indent_;
};

// Empty string when `text` is one valid JSON value (RFC 8259), otherwise a message with the
// byte offset of the first error.
std::string jsonSyntaxError(std::string_view text);

}  // namespace slider::ground_station
