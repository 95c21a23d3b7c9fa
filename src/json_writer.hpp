#pragma once
// A tiny JSON writer for the sidecar (private to ccr_io): objects, arrays, strings
// with escaping, numbers at full precision (%.17g, locale-free), non-finite as null.

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "utf8.hpp"

namespace ccr::io::detail {

/// x at full precision ("%.17g" via std::to_chars, independent of the C locale).
inline std::string format_double(double x) {
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, 17);
  return std::string(buf, r.ptr);
}

/// Appends x at full precision to out.
inline void append_double(std::string& out, double x) {
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, 17);
  out.append(buf, r.ptr);
}

/// Short form for messages ("%.6g").
inline std::string short_double(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

class JsonWriter {
 public:
  JsonWriter() { out_.reserve(4096); }

  JsonWriter& begin_object() { return open('{'); }
  JsonWriter& end_object() { return close('}'); }
  JsonWriter& begin_array(bool inline_items = false) {
    open('[');
    inline_.back() = inline_items;
    return *this;
  }
  JsonWriter& end_array() { return close(']'); }

  JsonWriter& key(std::string_view k) {
    separator();
    string_literal(k);
    out_ += ": ";
    after_key_ = true;
    return *this;
  }

  JsonWriter& value(double x) {
    item();
    if (std::isfinite(x)) append_double(out_, x);
    else out_ += "null";
    return *this;
  }
  JsonWriter& value(long long x) {
    item();
    out_ += std::to_string(x);
    return *this;
  }
  JsonWriter& value(long x) { return value(static_cast<long long>(x)); }
  JsonWriter& value(int x) { return value(static_cast<long long>(x)); }
  JsonWriter& value(bool b) {
    item();
    out_ += b ? "true" : "false";
    return *this;
  }
  JsonWriter& value(std::string_view s) {
    item();
    string_literal(s);
    return *this;
  }
  JsonWriter& value(const char* s) { return value(std::string_view(s)); }
  JsonWriter& value(const std::string& s) { return value(std::string_view(s)); }
  JsonWriter& null() {
    item();
    out_ += "null";
    return *this;
  }
  /// Inserts an already formatted JSON value (e.g. a nested document).
  JsonWriter& raw(std::string_view json) {
    item();
    // Re-indent the nested document to the current depth.
    const std::string pad = "\n" + std::string(2 * depth(), ' ');
    for (char c : json) {
      if (c == '\n') out_ += pad;
      else out_ += c;
    }
    return *this;
  }

  template <typename Range>
  JsonWriter& numbers(const Range& r) {
    begin_array(true);
    for (const auto& x : r) value(static_cast<double>(x));
    return end_array();
  }

  const std::string& str() const { return out_; }

 private:
  std::size_t depth() const { return first_.size(); }

  JsonWriter& open(char c) {
    item();
    out_ += c;
    first_.push_back(true);
    inline_.push_back(false);
    return *this;
  }
  JsonWriter& close(char c) {
    const bool empty = first_.back();
    const bool inl = inline_.back();
    first_.pop_back();
    inline_.pop_back();
    if (!empty && !inl) newline();
    out_ += c;
    return *this;
  }
  void newline() {
    out_ += '\n';
    out_.append(2 * depth(), ' ');
  }
  void separator() {
    if (first_.empty()) return;
    if (!first_.back()) out_ += ',';
    first_.back() = false;
    if (inline_.back()) {
      if (out_.back() == ',') out_ += ' ';
    } else {
      newline();
    }
  }
  void item() {
    if (after_key_) {
      after_key_ = false;
      return;
    }
    separator();
  }
  /// A JSON string; a byte that is not valid UTF-8 (e.g. in a file name) becomes U+FFFD,
  /// so that the document always parses.
  void string_literal(std::string_view s) {
    out_ += '"';
    while (!s.empty()) {
      const std::size_t bad = invalid_utf8_at(s);
      escape(s.substr(0, bad));
      if (bad == std::string_view::npos) break;
      out_ += "\\ufffd";
      s.remove_prefix(bad + 1);
    }
    out_ += '"';
  }
  void escape(std::string_view s) {
    for (unsigned char c : s) {
      switch (c) {
        case '"': out_ += "\\\""; break;
        case '\\': out_ += "\\\\"; break;
        case '\n': out_ += "\\n"; break;
        case '\r': out_ += "\\r"; break;
        case '\t': out_ += "\\t"; break;
        case '\b': out_ += "\\b"; break;
        case '\f': out_ += "\\f"; break;
        default:
          if (c < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            out_ += buf;
          } else {
            out_ += static_cast<char>(c);
          }
      }
    }
  }

  std::string out_;
  std::vector<bool> first_;
  std::vector<bool> inline_;
  bool after_key_ = false;
};

}  // namespace ccr::io::detail
