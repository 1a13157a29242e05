#pragma once
// A result file as an animated 3-D scene: every body as a triangle mesh in its own frame, the
// static bodies' poses, and the moving bodies' (robot links, the object) world poses at a fixed
// frame rate. The HTML page and the glTF export both draw this one scene.
//
//   const ResultFile result = readResultFile("out.h5");
//   const view::AnimatedScene scene = view::buildScene(result);
//   // scene.tracks[body.track][frame] is the world pose of a moving body at scene.frame_times[frame]
//
// Robot links show their URDF visual geometry (meshes through assimp, boxes, cylinders, spheres);
// a link without visual elements shows its collision geometry instead, so that a robot described
// for planning only is still seen. Link poses are the project's forward kinematics of /trajectory/q
// on the models rebuilt from the stored URDF text (as the verifier does).

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "dcgplan/core/pose.hpp"
#include "dcgplan/io/result_data.hpp"
#include "dcgplan/scenario/scenario.hpp"

namespace dcgplan::view {

// Triangles with one colour per vertex, in the body frame.
struct Mesh {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> colors;  // rgb in [0, 1], one per position
  std::vector<std::uint32_t> indices;   // three per triangle
  std::size_t triangles() const { return indices.size() / 3; }
  // Appends `other` placed at `pose` (in this mesh's frame).
  void append(const Mesh& other, const Pose& pose);
};

// Per-vertex normals: the area-weighted mean of the normals of the triangles at each vertex.
std::vector<Eigen::Vector3f> vertexNormals(const Mesh& mesh);

enum class BodyKind { kLink, kObject, kSurface, kObstacle, kGoal };
const char* bodyKindName(BodyKind kind);  // "link", "object", "surface", "obstacle", "goal"

struct Body {
  std::string name;  // "A/link_3", the object's name, "surface/table", "obstacle/wall", "goal"
  BodyKind kind = BodyKind::kLink;
  Mesh mesh;
  float opacity = 1.0f;          // the goal region is translucent
  int track = -1;                // index into AnimatedScene::tracks for a moving body, -1 if static
  Pose pose = Pose::Identity();  // world pose of a static body
};

// A surface whose material moves (a conveyor belt): the page draws stripes moving with it.
struct MovingSurface {
  std::string name;
  Pose pose = Pose::Identity();  // centre of the top face
  Eigen::Vector2d extent = Eigen::Vector2d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
};

struct AnimatedScene {
  std::vector<Body> bodies;
  std::vector<MovingSurface> moving_surfaces;
  std::vector<double> frame_times;          // strictly increasing, from the first sample's time
  std::vector<Eigen::Index> frame_samples;  // the /trajectory row shown at each frame
  std::vector<std::vector<Pose>> tracks;    // [track][frame]: world pose of a moving body
  // A run without a plan: the moving bodies' world poses at each of result.closest's nodes
  // (nearest the goal first), in the order of `tracks`; empty when the result has no /closest.
  std::vector<std::vector<Pose>> node_poses;  // [node][track]
};

struct SceneOptions {
  double frame_rate = 30.0;  // frames per second of trajectory time
};

// The trajectory rows shown at `frame_rate`: the first row at or after each multiple of
// 1 / frame_rate, always the first and the last row, each row at most once.
std::vector<Eigen::Index> frameSamples(const Eigen::VectorXd& t, double frame_rate);

// Throws InputError for a robot whose stored URDF does not rebuild, a visual mesh that does not
// resolve or read, a trajectory (or /closest) whose columns do not fit the robots, or an empty
// trajectory.
AnimatedScene buildScene(const ResultFile& result, const SceneOptions& options = {});

// The start state stored in /world as a trajectory of one sample at t = 0: the robots' start
// configurations, the object's start pose, the mode of its start support and the face on it.
TrajectoryData startTrajectory(const ResultFile& result);

// The result-file data of a scenario's start state, before planning: /world, /modes and a
// trajectory of one sample (the robots' start configurations, the object's start pose, the start
// mode), so that the scenario can be looked at like a result. Status "not planned".
ResultFile startStateResult(const Scenario& scenario);

// Robot `robot_index`'s colour (the order of /world/robots): a fixed palette of four, repeated.
// A link drawn from its collision geometry is in this colour; the page also tints a robot's
// white and grey visual meshes with it, so that two robots of one kind differ.
Eigen::Vector3f robotColor(std::size_t robot_index);

// The goal region's label: "goal", plus its orientation when the goal has one, e.g.
// "goal: -z up, yaw 60°–80°" (the up face as the scenario names it, the yaw range in degrees).
std::string goalLabel(const WorldData& world);

// Readable name of mode `index`, e.g. "on table, −z face" or "A holds, −z face".
std::string modeLabel(const ResultFile& result, std::size_t index);

}  // namespace dcgplan::view
