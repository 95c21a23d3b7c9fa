#pragma once
/// \file io/sha256.hpp
/// SHA-256 (FIPS 180-4), for the checksum of a trajectory CSV that its JSON sidecar
/// records, so that a reader can tell a matching CSV + JSON pair from a mixed one.
/// Part of ccr_io; checked against the FIPS 180-4 / NIST test vectors in tests/test_ccr_io.cpp.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace ccr::io {

/// Incremental SHA-256: update() with the bytes in order, then hex_digest() once.
class Sha256 {
 public:
  Sha256();
  /// Appends n bytes.
  void update(const void* data, std::size_t n);
  void update(std::string_view bytes) { update(bytes.data(), bytes.size()); }
  /// The digest of everything appended, as 64 lowercase hex digits. Ends the hash.
  std::string hex_digest();

 private:
  void block(const unsigned char* p);

  std::array<std::uint32_t, 8> h_;
  std::array<unsigned char, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t length_ = 0;  ///< bytes appended
};

/// SHA-256 of a byte string, as 64 lowercase hex digits.
std::string sha256_hex(std::string_view bytes);

}  // namespace ccr::io
