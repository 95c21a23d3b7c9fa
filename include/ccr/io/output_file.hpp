#pragma once
/// \file io/output_file.hpp
/// An output file written through a temporary file and renamed over its target only on
/// commit, with the rules that keep an output from destroying what it does not own:
/// - it replaces only a regular file (a symbolic link is followed to the regular file it
///   names) or creates a new one; a FIFO, a device, a socket, a directory or a link to
///   one of them is refused (write to standard output with "-");
/// - it never replaces one of the run's inputs (same device and inode, links followed);
/// - the temporary file is ".ccr-" and 8 random characters in the target's folder (legal
///   wherever the target's name is), removed on failure, on destruction and, once
///   remove_temporaries_on_signals() was called, on SIGINT, SIGTERM and SIGHUP.
/// A SIGKILL (or a power cut) cannot be caught: it may leave a ".ccr-XXXXXXXX" file
/// beside the target; the target itself is then still intact.
/// Part of ccr_io.

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "ccr/error.hpp"

namespace ccr::io {

/// Output that cannot be written: a missing folder, a directory or special file in the
/// way, one of the run's inputs, no permission, a full disk, a closed standard output.
/// Nothing was created or changed. Status invalid_input.
class OutputError : public ccr::Error {
 public:
  explicit OutputError(const std::string& message) : ccr::Error(Status::invalid_input, message) {}
};

/// A target ("-" = standard output) written through a temporary file.
class OutputFile {
 public:
  /// Checks the target against the rules above (inputs: the files it must not replace)
  /// and creates the temporary file; for "-", an anonymous temporary file copied to
  /// standard output on commit (standard output must be open). Throws OutputError.
  OutputFile(std::string target, const std::vector<std::string>& inputs);
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  ~OutputFile();

  /// The stream to write to.
  std::FILE* get() const { return file_; }
  const std::string& target() const { return target_; }

  /// Flushes and closes the temporary file; throws OutputError (and discards) on a write error.
  void close();
  /// Renames the temporary file over the target (or copies it to standard output). Throws OutputError.
  void commit();
  /// Removes the temporary file (no-op after commit).
  void discard();

 private:
  [[noreturn]] void fail_write(int err);
  [[noreturn]] void fail_stdout(int err);

  std::string target_;  ///< as given, for messages
  std::string final_;   ///< the file renamed over: target_ with symbolic links resolved
  std::string temp_;
  int slot_ = -1;  ///< its entry in the signal-time removal list, or -1
  std::FILE* file_ = nullptr;
  std::unique_ptr<char[]> buffer_;
  bool closed_ = false;
  bool done_ = false;  ///< committed or discarded
};

/// Installs handlers for SIGINT, SIGTERM and SIGHUP that remove every live temporary
/// file of an OutputFile, then restore the default action and re-raise the signal, so
/// that the process ends with the conventional status (128 + signal in a shell).
/// For programs (ccr_sim); a library user with own handlers may skip it.
void remove_temporaries_on_signals();

}  // namespace ccr::io
