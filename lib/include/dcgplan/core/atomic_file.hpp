#pragma once
// Writing files so that a crash never leaves a half-written one under the final name: a temporary
// file next to the target, written and synced, then renamed over it (the result writer, the
// viewer's page and the exports).

#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace dcgplan {

// A new name for a temporary file next to `target` (in its folder, so that renaming it onto the
// target is atomic): .NAME.tmp-PID-N-RANDOM.
std::filesystem::path temporaryPathNextTo(const std::filesystem::path& target);

// Makes a rename in `folder` durable; best effort (not every file system can sync a folder).
void syncFolder(const std::filesystem::path& folder);

// What writeFileAtomically throws: what() is "cannot write PATH: REASON".
class FileWriteError : public std::runtime_error {
 public:
  FileWriteError(const std::filesystem::path& path, std::string reason)
      : std::runtime_error("cannot write " + path.string() + ": " + reason), reason_(std::move(reason)) {}
  const std::string& reason() const { return reason_; }  // a missing folder, a full disk, ...

 private:
  std::string reason_;
};

// Writes `bytes` to `path` atomically: a temporary file next to it, written and synced, renamed
// over it, the folder synced. `before_rename` (if any) runs once the bytes are on the disk (tests
// inject faults there). Throws FileWriteError (a missing folder, a folder under that name, a full
// disk, ...); nothing is left behind then, whatever was thrown.
void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes,
                         const std::function<void()>& before_rename = {});

}  // namespace dcgplan
