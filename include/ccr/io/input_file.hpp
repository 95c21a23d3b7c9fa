#pragma once
/// \file io/input_file.hpp
/// Reading an input file (a scenario, a samples CSV) safely: only a regular file (never
/// a FIFO, a device such as /dev/zero, a socket or a directory, which could hang the
/// reader or exhaust its memory), and only up to a size cap checked before reading.
/// Part of ccr_io.

#include <cstddef>
#include <string>

namespace ccr::io {

/// Size cap of a scenario file: 16 MiB.
constexpr std::size_t kMaxScenarioBytes = std::size_t(16) << 20;
/// Size cap of a samples CSV (path.file): 256 MiB.
constexpr std::size_t kMaxSamplesBytes = std::size_t(256) << 20;

/// The content of a file, or why it was refused.
struct InputText {
  std::string text;   ///< the bytes read (empty on failure)
  std::string error;  ///< empty on success, else the rule broken, e.g. "is a FIFO, not a regular file"
};

/// Reads the whole of `path` (symbolic links followed) if it is a regular file of at
/// most max_bytes bytes. Opens without blocking (a FIFO never hangs the call), checks the
/// type and size on the open file, then reads at most max_bytes + 1 bytes (a file that
/// grows past the cap while read is refused too). `kind` names the file in the rule,
/// e.g. "scenario file". Never throws for a bad file; the error names the rule, not the path.
InputText read_input_file(const std::string& path, std::size_t max_bytes, const char* kind);

/// True if a and b name the same existing file (device and inode, symbolic links followed).
bool same_file(const std::string& a, const std::string& b);

}  // namespace ccr::io
