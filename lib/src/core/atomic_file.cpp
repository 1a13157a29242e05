#include "dcgplan/core/atomic_file.hpp"

#include <fcntl.h>
#include <fmt/core.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <random>
#include <stdexcept>

namespace dcgplan {

namespace fs = std::filesystem;

namespace {

void writeNewFile(const fs::path& path, std::string_view bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) throw std::runtime_error(std::strerror(errno));
  std::size_t done = 0;
  int error = 0;
  while (done < bytes.size() && error == 0) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      error = n < 0 ? errno : EIO;
    else
      done += static_cast<std::size_t>(n);
  }
  if (error == 0 && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) throw std::runtime_error(std::strerror(error));
}

}  // namespace

fs::path temporaryPathNextTo(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  std::random_device rd;
  return target.parent_path() /
         fmt::format(".{}.tmp-{}-{}-{:x}", target.filename().string(), ::getpid(), counter++, rd());
}

void syncFolder(const fs::path& folder) {
  const int fd = ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  (void)::fsync(fd);
  ::close(fd);
}

void writeFileAtomically(const fs::path& path, std::string_view bytes, const std::function<void()>& before_rename) {
  const fs::path temp = temporaryPathNextTo(path);
  std::error_code ec;
  try {
    if (fs::is_directory(path, ec)) throw std::runtime_error("is a folder");
    writeNewFile(temp, bytes);
    if (before_rename) before_rename();
    fs::rename(temp, path, ec);
    if (ec) throw std::runtime_error(ec.message());
    syncFolder(path.parent_path());
  } catch (const std::exception& e) {
    fs::remove(temp, ec);
    throw FileWriteError(path, e.what());
  } catch (...) {
    fs::remove(temp, ec);
    throw;
  }
}

}  // namespace dcgplan
