#include <charconv>
#include <cmath>

#include "dcgplan/core/error.hpp"
#include "dcgplan/core/index.hpp"
#include "dcgplan/view/export.hpp"

namespace dcgplan::view {

namespace {

// Shortest text that reads back as the same double ("nan" for NaN, as pandas reads it).
void appendNumber(std::string& out, double value) {
  if (std::isnan(value)) {
    out += "nan";
    return;
  }
  char text[32];
  const std::to_chars_result result = std::to_chars(text, text + sizeof text, value);
  out.append(text, result.ptr);
}

// RFC 4180: a field with a comma, a quote or a line break is quoted, its quotes doubled.
void appendField(std::string& out, const std::string& field) {
  if (field.find_first_of(",\"\n\r") == std::string::npos) {
    out += field;
    return;
  }
  out += '"';
  for (const char c : field) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

}  // namespace

std::string trajectoryCsv(const ResultFile& result) {
  const TrajectoryData& trajectory = result.trajectory;
  if (trajectory.size() == 0)  // a header alone would read as an empty plan
    throw InputError(Diagnostic{"/trajectory", 0, 0, "",
                                "the result holds no trajectory to export (status " + result.result.status + ")"});
  std::string out = "t";
  for (const std::string& joint : trajectory.joint_names) {
    out += ',';
    appendField(out, joint);
  }
  for (const char* part : {"_x", "_y", "_z", "_qw", "_qx", "_qy", "_qz"}) {  // the object's pose, under its name
    out += ',';
    appendField(out, result.world.object_name + part);
  }
  out += ",mode\n";
  for (Eigen::Index k = 0; k < trajectory.t.size(); ++k) {
    appendNumber(out, trajectory.t[k]);
    for (Eigen::Index j = 0; j < trajectory.q.cols(); ++j) {
      out += ',';
      appendNumber(out, trajectory.q(k, j));
    }
    for (int c = 0; c < 7; ++c) {
      out += ',';
      appendNumber(out, trajectory.object_pose(k, c));
    }
    out += ',';
    const std::size_t mode = static_cast<std::size_t>(at(trajectory.mode, k));
    appendField(out, mode < result.modes.name.size() ? result.modes.name[mode] : std::to_string(mode));
    out += '\n';
  }
  return out;
}

}  // namespace dcgplan::view
