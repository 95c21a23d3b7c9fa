#pragma once
/// \file report.hpp
/// The firmware's output lines, formatted without printf and without the heap: text, integers,
/// and floating-point numbers as their exact IEEE bits in hex (what the test parses) beside an
/// approximate decimal for people. One Line collects a line in a fixed buffer and hands it
/// to a sink (semihosting on the target, stdout on the host).

#include <cstdint>
#include <cstring>
#include <type_traits>

namespace report {

/// Writes one NUL-terminated line (with its '\n').
using Sink = void (*)(const char*);

class Line {
 public:
  explicit Line(Sink sink) : sink_(sink) {}
  Line(const Line&) = delete;
  Line& operator=(const Line&) = delete;
  ~Line() {
    put('\n');
    buf_[n_] = '\0';
    sink_(buf_);
  }

  Line& text(const char* s) {
    while (*s) put(*s++);
    return *this;
  }
  Line& integer(long long v) {
    if (v < 0) put('-');
    unsigned long long u = v < 0 ? 0ULL - static_cast<unsigned long long>(v) : static_cast<unsigned long long>(v);
    char digits[24];
    int k = 0;
    do {
      digits[k++] = static_cast<char>('0' + u % 10);
      u /= 10;
    } while (u != 0);
    while (k > 0) put(digits[--k]);
    return *this;
  }
  /// x as 0x followed by its IEEE bits (8 hex digits for float, 16 for double), then
  /// " (" an approximate decimal ")".
  template <typename S>
  Line& number(S x) {
    static_assert(sizeof(S) == 4 || sizeof(S) == 8, "float or double");
    using Bits = typename std::conditional<sizeof(S) == 4, std::uint32_t, std::uint64_t>::type;
    Bits bits;
    std::memcpy(&bits, &x, sizeof bits);
    text("0x");
    for (int shift = 8 * static_cast<int>(sizeof bits) - 4; shift >= 0; shift -= 4)
      put("0123456789abcdef"[(bits >> shift) & 0xF]);
    text(" (");
    decimal(x);
    return text(")");
  }

 private:
  void put(char c) {
    if (n_ + 2 < sizeof buf_) buf_[n_++] = c;
  }
  /// d.dddddde+XX with the digits of the scalar's own arithmetic (display only).
  template <typename S>
  void decimal(S x) {
    if (x != x) {
      text("nan");
      return;
    }
    if (x < S(0)) {
      put('-');
      x = -x;
    }
    if (x > S(1e30)) {
      text("inf");
      return;
    }
    int e = 0;
    if (x != S(0)) {
      while (x >= S(10)) x /= S(10), ++e;
      while (x < S(1)) x *= S(10), --e;
    }
    const int digits = sizeof(S) == 4 ? 7 : 15;
    for (int i = 0; i < digits; ++i) {
      const int d = static_cast<int>(x);
      put(static_cast<char>('0' + (d < 0 ? 0 : d > 9 ? 9 : d)));
      if (i == 0) put('.');
      x = (x - S(d)) * S(10);
    }
    put('e');
    integer(e);
  }

  Sink sink_;
  char buf_[160];
  unsigned n_ = 0;
};

}  // namespace report
