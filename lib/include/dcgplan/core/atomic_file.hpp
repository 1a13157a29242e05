#pragma once
// Writing files so that a crash never leaves a half-written one under the final name: a temporary
// file next to the target, written and synced, then renamed over it (the result writer, the
// viewer's page and the exports).

#include <filesystem>
#include <string_view>

namespace dcgplan {

// A new name for a temporary file next to `target` (in its folder, so that renaming it onto the
// target is atomic): .NAME.tmp-PID-N-RANDOM.
std::filesystem::path temporaryPathNextTo(const std::filesystem::path& target);

// Makes a rename in `folder` durable; best effort (not every file system can sync a folder).
void syncFolder(const std::filesystem::path& folder);

// Writes `bytes` to `path` atomically. Throws std::runtime_error "cannot write PATH: why" (a
// missing folder, a folder under that name, a full disk, ...); nothing is left behind then.
void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace dcgplan
