#include "dcgplan/view/scene.hpp"
#include "dcgplan/core/index.hpp"

#include <fmt/core.h>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numbers>

#include "dcgplan/core/error.hpp"
#include "dcgplan/core/overloaded.hpp"
#include "dcgplan/geometry/shapes.hpp"
#include "dcgplan/io/result_file.hpp"
#include "dcgplan/io/world_layout.hpp"
#include "dcgplan/kinematics/algorithms.hpp"
#include "dcgplan/kinematics/model.hpp"
#include "dcgplan/modes/object_shape.hpp"
#include "dcgplan/modes/scenario_modes.hpp"

namespace dcgplan::view {

namespace {

using Color = Eigen::Vector3f;

// Colours that keep the bodies apart on screen; the object's red is used by nothing else.
const Color kObjectColor(0.86f, 0.12f, 0.10f);
const Color kSurfaceColor(0.62f, 0.55f, 0.45f);
const Color kMovingSurfaceColor(0.25f, 0.25f, 0.28f);
const Color kObstacleColor(0.55f, 0.62f, 0.70f);
const Color kGoalColor(0.15f, 0.75f, 0.30f);
const Color kRobotColors[] = {
    {0.95f, 0.60f, 0.15f}, {0.20f, 0.45f, 0.90f}, {0.60f, 0.35f, 0.80f}, {0.30f, 0.70f, 0.70f}};
constexpr float kGoalOpacity = 0.3f;
constexpr int kRoundSegments = 24;  // around a cylinder or a sphere

[[noreturn]] void fail(const std::string& where, const std::string& message) {
  throw InputError(Diagnostic{where, 0, 0, "", message});
}

void addVertex(Mesh& mesh, const Eigen::Vector3d& p, const Color& color) {
  mesh.positions.push_back(p.cast<float>());
  mesh.colors.push_back(color);
}

void addQuad(Mesh& mesh, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
  mesh.indices.insert(mesh.indices.end(), {a, b, c, a, c, d});
}

// Four vertices of its own per face, so that faces stay flat when normals are averaged.
Mesh boxMesh(const Eigen::Vector3d& size, const Color& color) {
  Mesh mesh;
  const Eigen::Vector3d h = 0.5 * size;
  for (int axis = 0; axis < 3; ++axis) {
    for (const double sign : {1.0, -1.0}) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const auto base = static_cast<std::uint32_t>(mesh.positions.size());
      static constexpr double kCorners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
      for (const auto& corner : kCorners) {
        Eigen::Vector3d p;
        p[axis] = sign * h[axis];
        p[u] = corner[0] * h[u] * sign;  // keeps the winding counter-clockwise seen from outside
        p[v] = corner[1] * h[v];
        addVertex(mesh, p, color);
      }
      addQuad(mesh, base, base + 1, base + 2, base + 3);
    }
  }
  return mesh;
}

Mesh cylinderMesh(double radius, double length, const Color& color) {
  Mesh mesh;
  const double half = 0.5 * length;
  for (int cap = 0; cap < 2; ++cap) {  // caps: a centre and a ring each
    const double z = cap == 0 ? half : -half;
    const auto centre = static_cast<std::uint32_t>(mesh.positions.size());
    addVertex(mesh, Eigen::Vector3d(0, 0, z), color);
    for (int k = 0; k < kRoundSegments; ++k) {
      const double a = 2 * std::numbers::pi * k / kRoundSegments;
      addVertex(mesh, Eigen::Vector3d(radius * std::cos(a), radius * std::sin(a), z), color);
    }
    for (std::uint32_t k = 0; k < kRoundSegments; ++k) {
      const std::uint32_t a = centre + 1 + k, b = centre + 1 + (k + 1) % kRoundSegments;
      if (cap == 0)
        mesh.indices.insert(mesh.indices.end(), {centre, a, b});
      else
        mesh.indices.insert(mesh.indices.end(), {centre, b, a});
    }
  }
  const auto side = static_cast<std::uint32_t>(mesh.positions.size());  // side: its own ring pairs
  for (int k = 0; k < kRoundSegments; ++k) {
    const double a = 2 * std::numbers::pi * k / kRoundSegments;
    addVertex(mesh, Eigen::Vector3d(radius * std::cos(a), radius * std::sin(a), -half), color);
    addVertex(mesh, Eigen::Vector3d(radius * std::cos(a), radius * std::sin(a), half), color);
  }
  for (std::uint32_t k = 0; k < kRoundSegments; ++k) {
    const std::uint32_t next = (k + 1) % kRoundSegments;
    addQuad(mesh, side + 2 * k, side + 2 * next, side + 2 * next + 1, side + 2 * k + 1);
  }
  return mesh;
}

Mesh sphereMesh(double radius, const Color& color) {
  Mesh mesh;
  const int rings = kRoundSegments / 2;
  for (int i = 0; i <= rings; ++i) {
    const double polar = std::numbers::pi * i / rings;
    for (int k = 0; k <= kRoundSegments; ++k) {
      const double a = 2 * std::numbers::pi * k / kRoundSegments;
      addVertex(mesh,
                radius * Eigen::Vector3d(std::sin(polar) * std::cos(a), std::sin(polar) * std::sin(a), std::cos(polar)),
                color);
    }
  }
  const auto row = static_cast<std::uint32_t>(kRoundSegments + 1);
  for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(rings); ++i) {
    for (std::uint32_t k = 0; k < static_cast<std::uint32_t>(kRoundSegments); ++k) {
      addQuad(mesh, i * row + k, (i + 1) * row + k, (i + 1) * row + k + 1, i * row + k + 1);
    }
  }
  return mesh;
}

// The object's collision shape (ObjectShape::collisionShape) as drawn.
Mesh objectMesh(const geometry::Shape& shape, const Color& color) {
  return std::visit(Overloaded{
                        [&](const geometry::Box& b) { return boxMesh(b.size, color); },
                        [&](const geometry::Cylinder& c) { return cylinderMesh(c.radius, c.length, color); },
                        [&](const geometry::Sphere& s) { return sphereMesh(s.radius, color); },
                        [&](const geometry::Capsule& c) {
                          Mesh mesh = cylinderMesh(c.radius, c.length, color);
                          for (const double end : {-0.5, 0.5})
                            mesh.append(sphereMesh(c.radius, color), Pose(Eigen::Translation3d(0, 0, end * c.length)));
                          return mesh;
                        },
                        [&](const geometry::ConvexHull&) -> Mesh {
                          throw std::logic_error("the viewer draws an object of primitive shape only");
                        },
                    },
                    shape);
}

// A mesh file's triangles, scaled; its materials' colours unless the URDF gives one.
Mesh fileMesh(const kinematics::Mesh& m, const std::optional<Color>& urdf_color, const std::string& where) {
  if (m.path.empty())
    fail(where, "cannot resolve visual mesh '" + m.uri + "' (set ROS_PACKAGE_PATH to the folder of its package)");
  const geometry::TriangleMesh file = geometry::readTriangleMesh(m.path.string());
  // Vertices that differ only in what a viewer does not use (normals, texture coordinates) become
  // one: a COLLADA arm link has several times fewer distinct positions than vertices.
  Mesh mesh;
  std::map<std::array<float, 6>, std::uint32_t> index_of;
  std::vector<std::uint32_t> merged(file.vertices.size());
  for (std::size_t i = 0; i < file.vertices.size(); ++i) {
    const Eigen::Vector3f p = file.vertices[i].cwiseProduct(m.scale).cast<float>();
    const Color color = urdf_color ? *urdf_color : Color(file.vertex_colors[i].head<3>());
    const std::array<float, 6> key = {p.x(), p.y(), p.z(), color.x(), color.y(), color.z()};
    const auto [it, added] = index_of.emplace(key, static_cast<std::uint32_t>(mesh.positions.size()));
    if (added) {
      mesh.positions.push_back(p);
      mesh.colors.push_back(color);
    }
    merged[i] = it->second;
  }
  for (const Eigen::Vector3i& t : file.triangles) {
    const std::uint32_t a = at(merged, t[0]), b = at(merged, t[1]), c = at(merged, t[2]);
    if (a != b && b != c && a != c) mesh.indices.insert(mesh.indices.end(), {a, b, c});  // no area, nothing to draw
  }
  return mesh;
}

Mesh geometryMesh(const kinematics::Geometry& geometry, const std::optional<Color>& urdf_color, const Color& fallback,
                  const std::string& where) {
  const Color color = urdf_color.value_or(fallback);
  return std::visit(Overloaded{
                        [&](const kinematics::Box& b) { return boxMesh(b.size, color); },
                        [&](const kinematics::Cylinder& c) { return cylinderMesh(c.radius, c.length, color); },
                        [&](const kinematics::Sphere& s) { return sphereMesh(s.radius, color); },
                        [&](const kinematics::Mesh& m) { return fileMesh(m, urdf_color, where); },
                    },
                    geometry);
}

// What a link looks like in its own frame: its visual elements, or its collision shapes if it
// has no visual element.
Mesh linkMesh(const kinematics::Link& link, const Color& robot_color, const std::string& where) {
  Mesh mesh;
  if (!link.visuals.empty()) {
    for (const kinematics::VisualShape& v : link.visuals) {
      std::optional<Color> color;
      if (v.color) color = v.color->head<3>().cast<float>();
      mesh.append(geometryMesh(v.geometry, color, robot_color, where), v.origin);
    }
  } else {
    for (const kinematics::CollisionShape& c : link.collisions) {
      // Collision meshes carry no colour meant for the eye: the robot's own colour.
      mesh.append(geometryMesh(c.geometry, robot_color, robot_color, where), c.origin);
    }
  }
  return mesh;
}

kinematics::KinematicModel storedModel(const RobotWorldData& rw) {
  kinematics::ModelOptions options;
  for (const std::string& p : rw.package_paths) options.package_paths.emplace_back(p);
  for (std::size_t i = 0; i < rw.locked_joints.size() && static_cast<Eigen::Index>(i) < rw.locked_values.size(); ++i)
    options.locked_joints[rw.locked_joints[i]] = rw.locked_values[static_cast<Eigen::Index>(i)];
  const std::filesystem::path urdf_path(rw.urdf_path);
  return kinematics::KinematicModel::fromUrdfString(
      rw.urdf, urdf_path.parent_path(), options,
      rw.urdf_path.empty() ? "/world/robots/" + rw.name + "/urdf" : rw.urdf_path);
}

Pose poseOf(const Eigen::Matrix<double, 7, 1>& v) { return fromPoseVector(v); }

}  // namespace

void Mesh::append(const Mesh& other, const Pose& pose) {
  const auto base = static_cast<std::uint32_t>(positions.size());
  for (const Eigen::Vector3f& p : other.positions) positions.push_back((pose * p.cast<double>()).cast<float>());
  colors.insert(colors.end(), other.colors.begin(), other.colors.end());
  for (const std::uint32_t i : other.indices) indices.push_back(base + i);
}

std::vector<Eigen::Vector3f> vertexNormals(const Mesh& mesh) {
  std::vector<Eigen::Vector3f> normals(mesh.positions.size(), Eigen::Vector3f::Zero());
  for (std::size_t k = 0; k + 2 < mesh.indices.size(); k += 3) {
    const std::uint32_t a = mesh.indices[k], b = mesh.indices[k + 1], c = mesh.indices[k + 2];
    // The cross product's length is twice the area: larger triangles weigh more.
    const Eigen::Vector3f n = (mesh.positions[b] - mesh.positions[a]).cross(mesh.positions[c] - mesh.positions[a]);
    normals[a] += n;
    normals[b] += n;
    normals[c] += n;
  }
  for (Eigen::Vector3f& n : normals) n = n.norm() > 0 ? Eigen::Vector3f(n.normalized()) : Eigen::Vector3f::UnitZ();
  return normals;
}

Eigen::Vector3f robotColor(std::size_t robot_index) { return kRobotColors[robot_index % std::size(kRobotColors)]; }

const char* bodyKindName(BodyKind kind) {
  switch (kind) {
    case BodyKind::kLink: return "link";
    case BodyKind::kObject: return "object";
    case BodyKind::kSurface: return "surface";
    case BodyKind::kObstacle: return "obstacle";
    case BodyKind::kGoal: return "goal";
  }
  return "?";
}

std::vector<Eigen::Index> frameSamples(const Eigen::VectorXd& t, double frame_rate) {
  std::vector<Eigen::Index> rows;
  if (t.size() == 0) return rows;
  rows.push_back(0);
  const double period = 1.0 / frame_rate;
  double next = t[0] + period;
  for (Eigen::Index k = 1; k < t.size(); ++k) {
    if (t[k] >= next || k == t.size() - 1) {
      rows.push_back(k);
      while (next <= t[k]) next += period;
    }
  }
  return rows;
}

AnimatedScene buildScene(const ResultFile& result, const SceneOptions& options) {
  const TrajectoryData& trajectory = result.trajectory;
  const WorldData& world = result.world;
  if (trajectory.size() == 0)
    fail("/trajectory", "the result holds no trajectory to show (status " + result.result.status + ")");
  AnimatedScene scene;
  scene.frame_samples = frameSamples(trajectory.t, options.frame_rate);
  for (const Eigen::Index row : scene.frame_samples) scene.frame_times.push_back(trajectory.t[row]);
  const std::size_t frames = scene.frame_samples.size();
  // A run without a plan: the nodes nearest the goal, posed like the frames.
  const TreeData* closest = result.closest && result.closest->t.size() > 0 ? &*result.closest : nullptr;
  if (closest) {
    const auto nodes = static_cast<Eigen::Index>(closest->t.size());
    if (closest->q.rows() != nodes || closest->q.cols() != trajectory.q.cols())
      fail("/closest/q", "is " + std::to_string(closest->q.rows()) + " x " + std::to_string(closest->q.cols()) +
                             ", not " + std::to_string(nodes) + " x " + std::to_string(trajectory.q.cols()));
    if (closest->object_pose.rows() != nodes || closest->object_pose.cols() != 7)
      fail("/closest/object_pose",
           "has " + std::to_string(closest->object_pose.rows()) + " rows for " + std::to_string(nodes) + " nodes");
    scene.node_poses.resize(static_cast<std::size_t>(nodes));
  }

  // Robot links, posed by forward kinematics of their block of /trajectory/q.
  Eigen::Index offset = 0;
  for (std::size_t r = 0; r < world.robots.size(); ++r) {
    const RobotWorldData& rw = world.robots[r];
    const std::string where = "/world/robots/" + rw.name;
    const kinematics::KinematicModel model = storedModel(rw);
    if (offset + model.nq() > trajectory.q.cols())
      fail("/trajectory/q", "has " + std::to_string(trajectory.q.cols()) + " columns, too few for robot " + rw.name);
    kinematics::KinematicData data(model);
    const Pose base = poseOf(rw.base_pose);
    const Color color = robotColor(r);
    std::vector<int> link_track(static_cast<std::size_t>(model.numLinks()), -1);
    for (int l = 0; l < model.numLinks(); ++l) {
      Body body{rw.name + "/" + model.link(l).name,
                BodyKind::kLink,
                linkMesh(model.link(l), color, where),
                1.0f,
                -1,
                Pose::Identity()};
      if (body.mesh.positions.empty()) continue;  // nothing to draw (a frame-only link)
      body.track = static_cast<int>(scene.tracks.size());
      at(link_track, l) = body.track;
      scene.tracks.emplace_back(frames);
      scene.bodies.push_back(std::move(body));
    }
    for (std::size_t f = 0; f < frames; ++f) {
      const Eigen::VectorXd q = trajectory.q.row(scene.frame_samples[f]).segment(offset, model.nq()).transpose();
      kinematics::forwardKinematics(model, data, q, base);
      for (int l = 0; l < model.numLinks(); ++l) {
        const int track = at(link_track, l);
        if (track >= 0) at(scene.tracks, track)[f] = data.linkPose(l);
      }
    }
    for (std::size_t k = 0; k < scene.node_poses.size(); ++k) {  // tracks are numbered in link order
      const Eigen::VectorXd q = closest->q.row(static_cast<Eigen::Index>(k)).segment(offset, model.nq()).transpose();
      kinematics::forwardKinematics(model, data, q, base);
      for (int l = 0; l < model.numLinks(); ++l) {
        if (at(link_track, l) >= 0) scene.node_poses[k].push_back(data.linkPose(l));
      }
    }
    offset += model.nq();
  }
  if (offset != trajectory.q.cols())
    fail("/trajectory/q", "has " + std::to_string(trajectory.q.cols()) + " columns, the robots have " +
                              std::to_string(offset) + " joints");

  // The object.
  Body object{world.object_name,
              BodyKind::kObject,
              objectMesh(storedObjectShape(world)->collisionShape(), kObjectColor),
              1.0f,
              static_cast<int>(scene.tracks.size()),
              Pose::Identity()};
  scene.tracks.emplace_back(frames);
  for (std::size_t f = 0; f < frames; ++f)
    scene.tracks.back()[f] = poseOf(trajectory.object_pose.row(scene.frame_samples[f]).transpose());
  for (std::size_t k = 0; k < scene.node_poses.size(); ++k)
    scene.node_poses[k].push_back(poseOf(closest->object_pose.row(static_cast<Eigen::Index>(k)).transpose()));
  scene.bodies.push_back(std::move(object));

  // The static world: surfaces as slabs under their top face, obstacles, the goal region.
  for (const SurfaceWorldData& s : world.surfaces) {
    const bool moving = s.velocity.norm() > 0;
    const Pose top = poseOf(s.pose);
    const Pose slab_centre = top * Eigen::Translation3d(0, 0, -0.5 * geometry::kSurfaceSlabThickness);
    scene.bodies.push_back(Body{"surface/" + s.name, BodyKind::kSurface,
                                boxMesh(Eigen::Vector3d(s.extent.x(), s.extent.y(), geometry::kSurfaceSlabThickness),
                                        moving ? kMovingSurfaceColor : kSurfaceColor),
                                1.0f, -1, slab_centre});
    if (moving) scene.moving_surfaces.push_back(MovingSurface{s.name, top, s.extent, s.velocity});
  }
  for (const ObstacleWorldData& o : world.obstacles) {
    Mesh mesh;
    if (o.shape == "box") {
      mesh = boxMesh(o.size, kObstacleColor);
    } else {
      for (Eigen::Index v = 0; v < o.vertices.rows(); ++v)
        addVertex(mesh, o.vertices.row(v).transpose(), kObstacleColor);
      for (Eigen::Index k = 0; k < o.faces.rows(); ++k) {
        for (int c = 0; c < 3; ++c) {
          if (o.faces(k, c) < 0 || o.faces(k, c) >= o.vertices.rows())
            fail("/world/obstacles/" + o.name + "/faces",
                 "vertex index " + std::to_string(o.faces(k, c)) + " out of range");
          mesh.indices.push_back(static_cast<std::uint32_t>(o.faces(k, c)));
        }
      }
    }
    scene.bodies.push_back(Body{"obstacle/" + o.name, BodyKind::kObstacle, std::move(mesh), 1.0f, -1, poseOf(o.pose)});
  }
  Pose goal = Pose::Identity();
  goal.translation() = 0.5 * (world.goal_position_min + world.goal_position_max);
  scene.bodies.push_back(Body{"goal", BodyKind::kGoal,
                              boxMesh((world.goal_position_max - world.goal_position_min).cwiseMax(1e-3), kGoalColor),
                              kGoalOpacity, -1, goal});
  return scene;
}

TrajectoryData startTrajectory(const ResultFile& result) {
  const WorldData& world = result.world;
  TrajectoryData trajectory;
  trajectory.joint_names = trajectoryJointNames(world);
  const auto joints = static_cast<Eigen::Index>(trajectory.joint_names.size());
  trajectory.t = Eigen::VectorXd::Zero(1);
  trajectory.q = Eigen::MatrixXd::Zero(1, joints);
  Eigen::Index offset = 0;
  for (const RobotWorldData& robot : world.robots) {
    if (offset + robot.start.size() > joints)
      fail("/world/robots/" + robot.name, "start has more values than the robot has joints");
    trajectory.q.block(0, offset, 1, robot.start.size()) = robot.start.transpose();
    offset += robot.start.size();
  }
  trajectory.qd = trajectory.u = Eigen::MatrixXd::Zero(1, joints);
  trajectory.object_pose = world.object_start_pose.transpose();
  trajectory.object_twist = Eigen::MatrixXd::Zero(1, 6);
  // The mode: the start support with the face of the cube that lies on it.
  int start_mode = 0;
  const Pose object = poseOf(world.object_start_pose);
  for (const SurfaceWorldData& surface : world.surfaces) {
    if (surface.name != world.object_start_support) continue;
    const Eigen::Vector3d down = -poseOf(surface.pose).linear().col(2);
    const int face = storedObjectShape(world)->restingFace(object.linear().transpose() * down);
    for (std::size_t m = 0; m < result.modes.name.size(); ++m) {
      if (result.modes.support[m] == surface.name && result.modes.face[m] == face) start_mode = static_cast<int>(m);
    }
  }
  trajectory.mode = {start_mode};
  return trajectory;
}

ResultFile startStateResult(const Scenario& scenario) {
  ResultFile result = makeResultSkeleton(scenario, buildModeGraph(scenario));
  result.result.status = "not planned";
  result.result.planning_time_s = result.result.execution_time_s = result.result.first_solution_time_s = std::nan("");
  result.trajectory = startTrajectory(result);
  return result;
}

std::string goalLabel(const WorldData& world) {
  std::string orientation;
  if (!world.goal_up_face.empty()) orientation = world.goal_up_face + " up";
  if (world.goal_yaw_range) {
    const auto degrees = [](double radians) {  // one decimal, none when it is 0
      std::string out = fmt::format("{:.1f}", radians * 180.0 / std::numbers::pi);
      if (out.size() > 2 && out.compare(out.size() - 2, 2, ".0") == 0) out.resize(out.size() - 2);
      if (out == "-0") out = "0";
      return out + "\u00b0";
    };
    if (!orientation.empty()) orientation += ", ";
    orientation += "yaw " + degrees(world.goal_yaw_range->x()) + "\u2013" + degrees(world.goal_yaw_range->y());
  }
  return orientation.empty() ? "goal" : "goal: " + orientation;
}

std::string modeLabel(const ResultFile& result, std::size_t index) {
  const ModesData& modes = result.modes;
  if (index >= modes.name.size()) return "mode " + std::to_string(index);
  static const char* const kFaces[] = {"+x", "\u2212x", "+y", "\u2212y", "+z", "\u2212z"};
  const std::int32_t face = modes.face[index];
  const std::string face_name = face >= 0 && face < 6 ? kFaces[face] : std::to_string(face);
  const std::string& support = modes.support[index];
  for (const RobotWorldData& robot : result.world.robots) {
    if (robot.name == support) return support + " holds, " + face_name + " face";
  }
  return "on " + support + ", " + face_name + " face";
}

}  // namespace dcgplan::view
