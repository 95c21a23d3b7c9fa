// Output files through temporary files: the target rules, the rename on commit and the
// removal of temporaries on failure and on SIGINT / SIGTERM / SIGHUP.

#include "ccr/io/output_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <random>

#include "ccr/io/input_file.hpp"

namespace ccr::io {

namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------
// Temporaries the signal handler removes: fixed slots, async-signal-safe to read.

constexpr int kSlots = 16;
constexpr std::size_t kPathBytes = 4096;
char g_paths[kSlots][kPathBytes];
std::atomic<int> g_state[kSlots];  // 0 free, 1 being filled, 2 live
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler reads the slots");

int register_temporary(const std::string& path) {
  if (path.size() >= kPathBytes) return -1;
  for (int k = 0; k < kSlots; ++k) {
    int expected = 0;
    if (!g_state[k].compare_exchange_strong(expected, 1)) continue;
    std::memcpy(g_paths[k], path.c_str(), path.size() + 1);
    g_state[k].store(2);
    return k;
  }
  return -1;  // more live outputs than slots: this one is not removed on a signal
}

void unregister_temporary(int slot) {
  if (slot >= 0) g_state[slot].store(0);
}

/// SIGINT, SIGTERM and SIGHUP held back for its lifetime (delivered when it ends): a
/// temporary is created and registered as one step, so that a signal never finds it on
/// disk but not yet in the slots (it would be left behind).
class SignalsHeld {
 public:
  SignalsHeld() {
    sigset_t set;
    sigemptyset(&set);
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&set, sig);
    pthread_sigmask(SIG_BLOCK, &set, &old_);
  }
  ~SignalsHeld() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
  SignalsHeld(const SignalsHeld&) = delete;
  SignalsHeld& operator=(const SignalsHeld&) = delete;

 private:
  sigset_t old_;
};

extern "C" void remove_temporaries_and_reraise(int sig) {
  for (int k = 0; k < kSlots; ++k)
    if (g_state[k].load() == 2) ::unlink(g_paths[k]);
  std::signal(sig, SIG_DFL);
  std::raise(sig);  // delivered when the handler returns: the default action ends the process
}

// ---------------------------------------------------------------------------

/// "a FIFO (named pipe)", ... for a file that is neither regular nor a directory.
std::string special_kind(mode_t mode) {
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "a special file";
}

/// ".ccr-" and 8 random characters of [0-9a-z].
std::string temporary_name() {
  static thread_local std::mt19937_64 rng{std::random_device{}() ^ (static_cast<std::uint64_t>(::getpid()) << 32)};
  static const char chars[] = "0123456789abcdefghijklmnopqrstuvwxyz";
  std::string name = ".ccr-";
  for (int k = 0; k < 8; ++k) name += chars[rng() % 36];
  return name;
}

}  // namespace

OutputFile::OutputFile(std::string target, const std::vector<std::string>& inputs) : target_(std::move(target)) {
  const std::string cannot = "cannot write '" + target_ + "': ";
  if (target_.empty()) throw OutputError("no output path given (an empty name)");
  if (target_ == "-") {
    if (::fcntl(STDOUT_FILENO, F_GETFD) == -1)
      throw OutputError("cannot write the CSV to stdout: standard output is closed");
    file_ = std::tmpfile();
    if (!file_) throw OutputError("cannot stage the CSV for stdout: " + std::string(std::strerror(errno)));
  } else {
    if (target_.find('\0') != std::string::npos) throw OutputError(cannot + "the name contains a NUL byte");
    const fs::path p(target_);
    if (!p.has_filename()) throw OutputError(cannot + "it is a directory (give a file name)");
    for (const std::string& in : inputs)
      if (same_file(target_, in))
        throw OutputError(cannot + "it is '" + in + "', an input of the run (an output never replaces an input)");
    final_ = target_;
    struct stat ls {}, st {};
    if (::lstat(target_.c_str(), &ls) == 0) {
      const bool link = S_ISLNK(ls.st_mode);
      if (::stat(target_.c_str(), &st) != 0)
        throw OutputError(cannot + "it is a symbolic link to a missing file (" + std::strerror(errno) + ")");
      const std::string what = link ? "it is a symbolic link to " : "it is ";
      if (S_ISDIR(st.st_mode)) throw OutputError(cannot + what + "a directory (give a file name)");
      if (!S_ISREG(st.st_mode))
        throw OutputError(cannot + what + special_kind(st.st_mode) +
                          "; an output replaces only a regular file or creates a new one (-o - writes to stdout)");
      if (link) {
        std::error_code ec;
        final_ = fs::canonical(p, ec).string();
        if (ec) throw OutputError(cannot + "cannot resolve the symbolic link: " + ec.message());
      }
    } else if (errno != ENOENT) {
      throw OutputError(cannot + std::strerror(errno));
    }
    const fs::path folder = fs::path(final_).parent_path().empty() ? fs::path(".") : fs::path(final_).parent_path();
    std::error_code ec;
    if (!fs::exists(folder, ec))
      throw OutputError(cannot + "the folder '" + folder.string() + "' does not exist");
    if (!fs::is_directory(folder, ec)) throw OutputError(cannot + "'" + folder.string() + "' is not a folder");
    int fd = -1, err = 0;
    {
      const SignalsHeld held;
      for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
        temp_ = (fs::path(final_).parent_path() / temporary_name()).string();
        fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd < 0 && errno != EEXIST) break;
      }
      err = errno;
      if (fd >= 0) slot_ = register_temporary(temp_);
    }
    if (fd < 0) {
      temp_.clear();
      throw OutputError(cannot + "cannot create a temporary file in its folder: " + std::strerror(err));
    }
    file_ = ::fdopen(fd, "wb");
    if (!file_) {
      const int err = errno;
      ::close(fd);
      discard();
      throw OutputError(cannot + std::strerror(err));
    }
  }
  buffer_.reset(new char[1 << 20]);
  std::setvbuf(file_, buffer_.get(), _IOFBF, 1 << 20);
}

OutputFile::~OutputFile() { discard(); }

void OutputFile::close() {
  if (!file_ || closed_) return;
  const bool bad = std::ferror(file_) != 0;
  const int err = errno;
  if (target_ == "-") {
    if (bad || std::fflush(file_) != 0) fail_write(err);
    closed_ = true;
    return;
  }
  const int rc = std::fclose(file_);
  file_ = nullptr;
  closed_ = true;
  if (bad || rc != 0) fail_write(bad ? err : errno);
}

void OutputFile::commit() {
  close();
  if (target_ == "-") {
    std::rewind(file_);
    char buf[1 << 16];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, file_)) > 0)
      if (std::fwrite(buf, 1, n, stdout) != n) fail_stdout(errno);
    if (std::ferror(file_)) fail_stdout(errno);
    if (std::fflush(stdout) != 0) fail_stdout(errno);
    std::fclose(file_);
    file_ = nullptr;
    done_ = true;
    return;
  }
  if (std::rename(temp_.c_str(), final_.c_str()) != 0) {
    const int err = errno;
    discard();
    throw OutputError("cannot write '" + target_ + "': renaming '" + temp_ + "' over it failed: " + std::strerror(err));
  }
  unregister_temporary(slot_);
  slot_ = -1;
  done_ = true;
}

void OutputFile::discard() {
  if (done_) return;
  if (file_) {
    std::fclose(file_);
    file_ = nullptr;
  }
  if (!temp_.empty()) std::remove(temp_.c_str());
  unregister_temporary(slot_);
  slot_ = -1;
  done_ = true;
}

void OutputFile::fail_write(int err) {
  discard();
  throw OutputError("cannot write '" + target_ + "': " + std::strerror(err));
}

void OutputFile::fail_stdout(int err) {
  discard();
  throw OutputError("cannot write the CSV to stdout: " + std::string(std::strerror(err)));
}

void remove_temporaries_on_signals() {
  struct sigaction sa {};
  sa.sa_handler = remove_temporaries_and_reraise;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&sa.sa_mask, sig);  // one handler at a time
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(sig, &sa, nullptr);
}

}  // namespace ccr::io
