#include "slider/ground_station/json_writer.h"

#include <cmath>
#include <cctype>
#include <cstdio>
#include <stdexcept>

namespace slider::ground_station {

void JsonWriter::newline() {
  if (indent_ <= 0) return;
  out_ += '\n';
  out_.append(stack_.size() * static_cast<std::size_t>(indent_), ' ');
}

void JsonWriter::beforeValue() {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  if (stack_.empty()) {
    if (!out_.empty()) throw std::logic_error("JsonWriter: more than one top-level value");
    return;
  }
  Level& l = stack_.back();
  if (l.is_object) throw std::logic_error("JsonWriter: value inside an object without a key");
  if (!l.empty) out_ += ',';
  l.empty = false;
  newline();
}

JsonWriter& JsonWriter::key(std::string_view k) {
  if (stack_.empty() || !stack_.back().is_object || after_key_)
    throw std::logic_error("JsonWriter: key outside an object");
  Level& l = stack_.back();
  if (!l.empty) out_ += ',';
  l.empty = false;
  newline();
  out_ += '"';
  out_ += escape(k);
  out_ += indent_ > 0 ? "\": " : "\":";
  after_key_ = true;
  return *this;
}

JsonWriter& JsonWriter::beginObject() {
  beforeValue();
  out_ += '{';
  stack_.push_back({true, true});
  return *this;
}

JsonWriter& JsonWriter::endObject() {
  if (stack_.empty() || !stack_.back().is_object || after_key_)
    throw std::logic_error("JsonWriter: endObject without matching beginObject");
  const bool empty = stack_.back().empty;
  stack_.pop_back();
  if (!empty) newline();
  out_ += '}';
  return *this;
}

JsonWriter& JsonWriter::beginArray() {
  beforeValue();
  out_ += '[';
  stack_.push_back({false, true});
  return *this;
}

JsonWriter& JsonWriter::endArray() {
  if (stack_.empty() || stack_.back().is_object)
    throw std::logic_error("JsonWriter: endArray without matching beginArray");
  const bool empty = stack_.back().empty;
  stack_.pop_back();
  if (!empty) newline();
  out_ += ']';
  return *this;
}

JsonWriter& JsonWriter::value(double v) {
  if (!std::isfinite(v)) return null();
  beforeValue();
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  out_ += buf;
  return *this;
}

JsonWriter& JsonWriter::value(std::int64_t v) {
  beforeValue();
  out_ += std::to_string(v);
  return *this;
}

JsonWriter& JsonWriter::value(std::uint64_t v) {
  beforeValue();
  out_ += std::to_string(v);
  return *this;
}

JsonWriter& JsonWriter::value(bool v) {
  beforeValue();
  out_ += v ? "true" : "false";
  return *this;
}

JsonWriter& JsonWriter::value(std::string_view v) {
  beforeValue();
  out_ += '"';
  out_ += escape(v);
  out_ += '"';
  return *this;
}

JsonWriter& JsonWriter::null() {
  beforeValue();
  out_ += "null";
  return *this;
}

JsonWriter& JsonWriter::raw(std::string_view json_text) {
  const std::string err = jsonSyntaxError(json_text);
  if (!err.empty()) throw std::invalid_argument("JsonWriter::raw: " + err);
  beforeValue();
  out_ += json_text;
  return *this;
}

const std::string& JsonWriter::str() const {
  if (!stack_.empty() || after_key_) throw std::logic_error("JsonWriter: document not closed");
  return out_;
}

std::string JsonWriter::escape(std::string_view s) {
  std::string r;
  r.reserve(s.size());
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"': r += "\\\""; break;
      case '\\': r += "\\\\"; break;
      case '\n': r += "\\n"; break;
      case '\r': r += "\\r"; break;
      case '\t': r += "\\t"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
          r += buf;
        } else {
          r += ch;
        }
    }
  }
  return r;
}

namespace {

// Recursive-descent syntax checker; depth-limited so hostile input cannot blow the stack.
class Checker {
 public:
  explicit Checker(std::string_view t) : t_(t) {}
  std::string run() {
    try {
      ws();
      valueAt(0);
      ws();
      if (i_ != t_.size()) fail("trailing characters");
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return {};
  }

 private:
  [[noreturn]] void fail(const char* what) const {
    throw std::runtime_error(std::string("invalid JSON at byte ") + std::to_string(i_) + ": " + what);
  }
  void ws() {
    while (i_ < t_.size() && (t_[i_] == ' ' || t_[i_] == '\n' || t_[i_] == '\r' || t_[i_] == '\t')) ++i_;
  }
  char peek() const { return i_ < t_.size() ? t_[i_] : '\0'; }
  void expect(char c) {
    if (peek() != c) fail("unexpected character");
    ++i_;
  }
  void literal(std::string_view lit) {
    if (t_.substr(i_, lit.size()) != lit) fail("bad literal");
    i_ += lit.size();
  }
  void string() {
    expect('"');
    while (true) {
      if (i_ >= t_.size()) fail("unterminated string");
      const auto c = static_cast<unsigned char>(t_[i_++]);
      if (c == '"') return;
      if (c < 0x20) fail("control character in string");
      if (c == '\\') {
        const char e = peek();
        ++i_;
        if (e == 'u') {
          for (int k = 0; k < 4; ++k) {
            if (!std::isxdigit(static_cast<unsigned char>(peek()))) fail("bad \\u escape");
            ++i_;
          }
        } else if (std::string_view("\"\\/bfnrt").find(e) == std::string_view::npos) {
          fail("bad escape");
        }
      }
    }
  }
  void digits() {
    if (!std::isdigit(static_cast<unsigned char>(peek()))) fail("digit expected");
    while (std::isdigit(static_cast<unsigned char>(peek()))) ++i_;
  }
  void number() {
    if (peek() == '-') ++i_;
    if (peek() == '0') {
      ++i_;
    } else {
      digits();
    }
    if (peek() == '.') {
      ++i_;
      digits();
    }
    if (peek() == 'e' || peek() == 'E') {
      ++i_;
      if (peek() == '+' || peek() == '-') ++i_;
      digits();
    }
  }
  void valueAt(int depth) {
    if (depth > 256) fail("nesting too deep");
    const char c = peek();
    if (c == '{') {
      ++i_;
      ws();
      if (peek() == '}') { ++i_; return; }
      while (true) {
        ws();
        string();
        ws();
        expect(':');
        ws();
        valueAt(depth + 1);
        ws();
        if (peek() == ',') { ++i_; continue; }
        expect('}');
        return;
      }
    }
    if (c == '[') {
      ++i_;
      ws();
      if (peek() == ']') { ++i_; return; }
      while (true) {
        ws();
        valueAt(depth + 1);
        ws();
        if (peek() == ',') { ++i_; continue; }
        expect(']');
        return;
      }
    }
    if (c == '"') return string();
    if (c == 't') return literal("true");
    if (c == 'f') return literal("false");
    if (c == 'n') return literal("null");
    if (c == '-' || std::isdigit(static_cast<unsigned char>(c))) return number();
    fail(i_ >= t_.size() ? "unexpected end of input" : "unexpected character");
  }
  std::string_view t_;
  std::size_t i_ = 0;
};

}  // namespace

std::string jsonSyntaxError(std::string_view text) { return Checker(text).run(); }

}  // namespace slider::ground_station
