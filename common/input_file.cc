#include "common/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "common/errors.h"

namespace armloop {
namespace {

const char* kind_of(mode_t mode) {
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISSOCK(mode)) return "a socket";
  return "a special file";
}

// An open file descriptor that closes itself.
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  Fd(Fd&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  Fd& operator=(Fd&&) = delete;
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }

 private:
  int fd_;
};

// Opens `path` and checks its type and size on the descriptor itself (no window between the check
// and the read). O_NONBLOCK: opening a FIFO without a writer would otherwise block for ever.
Fd open_checked(const std::string& path, std::size_t max_bytes, const std::string& what) {
  Fd fd(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY));
  if (fd.get() < 0) {
    throw InputError(path + ": cannot open the " + what + " (" + std::strerror(errno) + ")");
  }
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) {
    throw InputError(path + ": cannot stat the " + what + " (" + std::strerror(errno) + ")");
  }
  if (!S_ISREG(st.st_mode)) {
    throw InputError(path + ": " + kind_of(st.st_mode) + ", not a regular file: the " + what +
                     " must be a regular file");
  }
  if (static_cast<unsigned long long>(st.st_size) > max_bytes) {
    throw InputError(path + ": " + std::to_string(st.st_size) + " bytes, more than the " +
                     byte_size_text(max_bytes) + " a " + what + " may hold");
  }
  return fd;
}

}  // namespace

std::string byte_size_text(std::size_t bytes) {
  if (bytes >= (1u << 20) && bytes % (1u << 20) == 0) return std::to_string(bytes >> 20) + " MiB";
  if (bytes >= (1u << 10) && bytes % (1u << 10) == 0) return std::to_string(bytes >> 10) + " KiB";
  return std::to_string(bytes) + " bytes";
}

void check_input_file(const std::string& path, std::size_t max_bytes, const std::string& what) {
  open_checked(path, max_bytes, what);
}

std::string read_input_file(const std::string& path, std::size_t max_bytes,
                            const std::string& what) {
  const Fd fd = open_checked(path, max_bytes, what);
  std::string text;
  char buffer[65536];
  for (;;) {
    const ssize_t n = ::read(fd.get(), buffer, sizeof buffer);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path + ": cannot read the " + what + " (" + std::strerror(errno) + ")");
    }
    if (n == 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
    // A file that grows while it is read (its size was checked at open) is held to the same limit.
    if (text.size() > max_bytes) {
      throw InputError(path + ": more than the " + byte_size_text(max_bytes) + " a " + what +
                       " may hold");
    }
  }
  return text;
}

}  // namespace armloop
