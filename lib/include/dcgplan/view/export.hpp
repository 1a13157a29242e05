#pragma once
// The plan in other tools' formats (docs/viewer.md): an animated glTF 2.0 binary (Blender, any
// glTF viewer) and the trajectory as CSV (a spreadsheet, pandas).
//
//   view::writeFileAtomically("plan.glb", view::gltfBinary(view::buildScene(result)));
//   view::writeFileAtomically("traj.csv", view::trajectoryCsv(result));

#include <string>

#include "dcgplan/io/result_data.hpp"
#include "dcgplan/view/scene.hpp"

namespace dcgplan::view {

// A .glb file: one node per body under a root node that turns the scene's z up into glTF's y up;
// each body a mesh (positions, normals, vertex colours, a material with its opacity) in its own
// frame; one animation "plan" with a translation and a rotation channel (linear) per moving body
// at the scene's frame times (none for a scene of one frame).
std::string gltfBinary(const AnimatedScene& scene, const std::string& generator = "dcgplan");

// One header line and one row per /trajectory sample: t, one column per joint (named by the
// trajectory's joint names, e.g. A/joint_1), the cube pose (cube_x cube_y cube_z cube_qw cube_qx
// cube_qy cube_qz) and the mode's name. Numbers in the shortest form that reads back exactly.
std::string trajectoryCsv(const ResultFile& result);

}  // namespace dcgplan::view
