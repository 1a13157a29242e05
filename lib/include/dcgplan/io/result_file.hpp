#pragma once
// Writing and reading result files (docs/result-format.md).
//
//   ResultFile result = makeResultSkeleton(scenario, graph);   // /scenario, /world, /modes, names
//   result.info.seed = ...; result.result = stats; result.trajectory.t = ...;
//   writeResultFile("out.h5", result);                        // atomic: temp file, then rename
//   ResultFile back = readResultFile("out.h5");
//
// The writer follows the layout exactly: strings are variable-length UTF-8, string lists are 1-D
// arrays of them, every 2-D dataset has a `columns` attribute, groups exist even when empty and
// datasets with zero rows are written with their full column count.

#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "dcgplan/io/result_data.hpp"
#include "dcgplan/modes/mode_graph.hpp"
#include "dcgplan/scenario/scenario.hpp"

namespace dcgplan {

inline constexpr const char* kResultFormatName = "dcgplan-result";
inline constexpr int kResultFormatVersion = 1;

// The resolved world exactly as the planner uses it: robots (base pose of the URDF root, actuated
// joint names, limits, locked joints, absolute URDF path, package paths, URDF text, start), the
// object, the goal, surfaces and obstacles (meshes loaded: scaled vertices and triangles in the
// obstacle frame). Throws InputError for an unreadable obstacle mesh.
WorldData makeWorldData(const Scenario& scenario);

// /modes from the mode graph.
ModesData makeModesData(const ModeGraph& graph);

// "robot/joint" for every actuated joint, robots in scenario order, root to tip.
std::vector<std::string> trajectoryJointNames(const WorldData& world);

// A result with everything that does not depend on the run: info.dcgplan_version,
// info.scenario_name, info.created_utc (now), scenario_yaml, world, modes and the joint names of
// the trajectory (its arrays are empty, 0 x J). The planner fills in the rest.
ResultFile makeResultSkeleton(const Scenario& scenario, const ModeGraph& graph);

// The current UTC time as ISO 8601, e.g. 2026-12-12T20:15:00Z.
std::string currentUtcTimestamp();

// A result file could not be written (I/O error, inconsistent sizes in the data).
class ResultWriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ResultWriteOptions {
  // Called after each top-level part has been written to the temporary file, with its name
  // ("/", "scenario", "world", "modes", "result", "trajectory", "plan", "tree", "closest", "progress") and
  // once more with "close" after the file was closed, before the rename. An exception thrown here
  // aborts the write like any I/O failure (for tests of the atomic write).
  std::function<void(std::string_view stage)> hook;
};

// Writes `result` to `path` atomically: into a temporary file in the same folder, closed, then
// renamed over `path`. On any failure the temporary file is removed, `path` is left as it was, and
// ResultWriteError is thrown saying what failed. Sizes are checked first (e.g. q must be N x J
// with J = joint_names.size()).
void writeResultFile(const std::filesystem::path& path, const ResultFile& result,
                     const ResultWriteOptions& options = {});

// Throws InputError unless a result file can be created at `path` (its folder exists and is
// writable, `path` is not a folder, and its name, with the temporary file's additions, fits the
// file system's limit). Call before a long run to fail early.
void checkResultFileWritable(const std::filesystem::path& path);

// When writing to the asked-for path failed after planning: the same result under a fallback
// name, dcgplan-result-<UTC time>-<pid>.h5, in that path's folder, else in the system's temporary
// folder. Returns where it was written; nullopt when neither worked.
std::optional<std::filesystem::path> writeResultFileElsewhere(const std::filesystem::path& wanted,
                                                              const ResultFile& result);

// Reads a whole result file back. Throws InputError naming the file for a missing file, a file
// that is not HDF5, one whose root attribute `format` is not "dcgplan-result", a newer
// format_version, or a missing or malformed part (saying which object).
ResultFile readResultFile(const std::filesystem::path& path);

}  // namespace dcgplan
