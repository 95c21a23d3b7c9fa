// Reading input files: regular files only, with a size cap checked before reading.

#include "ccr/io/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace ccr::io {

namespace {

/// "a FIFO", "a character device", ... for a file that is not regular.
const char* file_type(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "a special file";
}

/// Closes a file descriptor at the end of a scope.
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

InputText read_input_file(const std::string& path, std::size_t max_bytes, const char* kind) {
  InputText out;
  const std::string rule = std::string("a ") + kind + " must be a regular file";
  if (path.find('\0') != std::string::npos) {
    out.error = "the name contains a NUL byte";
    return out;
  }
  Fd f{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY)};
  if (f.fd < 0) {
    out.error = std::string("cannot open the ") + kind + ": " + std::strerror(errno);
    return out;
  }
  struct stat st {};
  if (::fstat(f.fd, &st) != 0) {
    out.error = std::string("cannot read the ") + kind + ": " + std::strerror(errno);
    return out;
  }
  if (!S_ISREG(st.st_mode)) {
    out.error = std::string("is ") + file_type(st.st_mode) + ", not a " + kind + " (" + rule + ")";
    return out;
  }
  const std::string cap = std::to_string(max_bytes) + " bytes (" + std::to_string(max_bytes >> 20) + " MiB)";
  if (static_cast<unsigned long long>(st.st_size) > max_bytes) {
    out.error = "holds " + std::to_string(static_cast<long long>(st.st_size)) + " bytes; a " + kind +
                " may hold at most " + cap;
    return out;
  }
  // Blocking reads from here (a regular file never blocks for long; O_NONBLOCK has no effect on it).
  out.text.resize(static_cast<std::size_t>(st.st_size) + 1);
  std::size_t got = 0;
  while (true) {
    if (got == out.text.size()) {
      if (out.text.size() > max_bytes) break;
      out.text.resize(std::min(max_bytes + 1, 2 * out.text.size()));
    }
    const ssize_t n = ::read(f.fd, &out.text[got], out.text.size() - got);
    if (n < 0) {
      if (errno == EINTR) continue;
      out.error = std::string("cannot read the ") + kind + ": " + std::strerror(errno);
      out.text.clear();
      return out;
    }
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  if (got > max_bytes) {
    out.error = "grew while read beyond the cap: a " + std::string(kind) + " may hold at most " + cap;
    out.text.clear();
    return out;
  }
  out.text.resize(got);
  return out;
}

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa {}, sb {};
  if (a.empty() || b.empty() || ::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

}  // namespace ccr::io
