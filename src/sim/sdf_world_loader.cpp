#include "lidar_active_slam/sim/sdf_world_loader.hpp"

#include <console_bridge/console.h>
#include <sdf/sdf.hh>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "lidar_active_slam/sim/mesh_loader.hpp"

namespace lidar_active_slam::sim {

std::vector<std::string> splitModelPath(const std::string& model_path) {
  std::vector<std::string> folders;
  std::size_t start = 0;
  while (start <= model_path.size()) {
    const std::size_t colon = model_path.find(':', start);
    const std::size_t end = colon == std::string::npos ? model_path.size() : colon;
    if (end > start) folders.push_back(model_path.substr(start, end - start));
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  return folders;
}

namespace {

namespace fs = std::filesystem;

Eigen::Isometry3d toEigen(const ignition::math::Pose3d& pose) {
  const auto& p = pose.Pos();
  const auto& q = pose.Rot();
  return Eigen::Translation3d(p.X(), p.Y(), p.Z()) * Eigen::Quaterniond(q.W(), q.X(), q.Y(), q.Z());
}

/// The pose of a frame-carrying element relative to its parent frame: resolved through the frame
/// graph (honours relative_to), or the raw pose when the graph cannot answer.
template <typename Element>
Eigen::Isometry3d poseInParent(const Element& element) {
  ignition::math::Pose3d pose;
  const sdf::Errors errors = element.SemanticPose().Resolve(pose);
  return toEigen(errors.empty() ? pose : element.RawPose());
}

class SdfWalker {
 public:
  SdfWalker(std::vector<std::string> search, World* world)
      : search_(std::move(search)), world_(world) {}

  void model(const sdf::Model& model, const Eigen::Isometry3d& parent, const std::string& prefix) {
    const std::string name = prefix + model.Name();
    const Eigen::Isometry3d model_pose = parent * poseInParent(model);
    for (uint64_t l = 0; l < model.LinkCount(); ++l) {
      const sdf::Link& link = *model.LinkByIndex(l);
      const Eigen::Isometry3d link_pose = model_pose * poseInParent(link);
      for (uint64_t c = 0; c < link.CollisionCount(); ++c) {
        const sdf::Collision& collision = *link.CollisionByIndex(c);
        collisionShape(collision, link_pose * poseInParent(collision),
                       name + "::" + link.Name() + "::" + collision.Name());
      }
    }
    for (uint64_t m = 0; m < model.ModelCount(); ++m) {
      this->model(*model.ModelByIndex(m), model_pose, name + "::");
    }
  }

 private:
  void collisionShape(const sdf::Collision& collision, const Eigen::Isometry3d& pose,
                      const std::string& name) {
    const sdf::Geometry& geometry = *collision.Geom();
    WorldShape shape;
    shape.name = name;
    shape.pose = pose;
    switch (geometry.Type()) {
      case sdf::GeometryType::BOX: {
        const auto size = geometry.BoxShape()->Size();
        shape.type = ShapeType::kBox;
        shape.size = Eigen::Vector3d(size.X(), size.Y(), size.Z());
        break;
      }
      case sdf::GeometryType::CYLINDER:
        shape.type = ShapeType::kCylinder;
        shape.radius = geometry.CylinderShape()->Radius();
        shape.length = geometry.CylinderShape()->Length();
        break;
      case sdf::GeometryType::SPHERE:
        shape.type = ShapeType::kSphere;
        shape.radius = geometry.SphereShape()->Radius();
        break;
      case sdf::GeometryType::PLANE: {
        const auto normal = geometry.PlaneShape()->Normal();
        shape.type = ShapeType::kPlane;
        shape.normal = Eigen::Vector3d(normal.X(), normal.Y(), normal.Z());
        break;
      }
      case sdf::GeometryType::MESH: {
        const sdf::Mesh& mesh = *geometry.MeshShape();
        const std::string file = resolve(mesh.Uri(), mesh.FilePath());
        if (file.empty()) {
          world_->skipped.push_back(name + ": mesh " + mesh.Uri() + " not found");
          return;
        }
        std::string error;
        const auto scale = mesh.Scale();
        shape.mesh = loadMeshFile(file, Eigen::Vector3d(scale.X(), scale.Y(), scale.Z()), &error);
        if (!shape.mesh) {
          world_->skipped.push_back(name + ": mesh " + file + " unreadable: " + error);
          return;
        }
        shape.type = ShapeType::kMesh;
        break;
      }
      case sdf::GeometryType::EMPTY:
        return;  // an empty collision has nothing to load and nothing to miss
      default:
        world_->skipped.push_back(name + ": unsupported geometry type " +
                                  std::to_string(static_cast<int>(geometry.Type())));
        return;
    }
    world_->shapes.push_back(std::move(shape));
  }

  /// model://name/rest along the search path; file:// and plain paths as they are or relative to
  /// the file that named them. "" when nothing exists.
  std::string resolve(const std::string& uri, const std::string& defined_in) const {
    const std::string model_scheme = "model://";
    const std::string file_scheme = "file://";
    if (uri.rfind(model_scheme, 0) == 0) {
      std::string rest = uri.substr(model_scheme.size());
      while (!rest.empty() && rest.front() == '/')
        rest.erase(0, 1);  // "model:///x" seen in the wild
      for (const std::string& folder : search_) {
        const fs::path candidate = fs::path(folder) / rest;
        if (fs::is_regular_file(candidate)) return candidate.string();
      }
      return "";
    }
    const std::string path = uri.rfind(file_scheme, 0) == 0 ? uri.substr(file_scheme.size()) : uri;
    if (fs::path(path).is_absolute()) return fs::is_regular_file(path) ? path : "";
    const fs::path relative = fs::path(defined_in).parent_path() / path;
    return fs::is_regular_file(relative) ? relative.string() : "";
  }

  std::vector<std::string> search_;
  World* world_;
};

/// An <actor>'s first scripted trajectory as a walking loop at its mean speed (Gazebo's actors
/// interpolate between timed waypoints; people here walk at a constant speed along them).
void addActor(const sdf::Actor& actor, World* world) {
  if (actor.TrajectoryCount() == 0 || actor.TrajectoryByIndex(0)->WaypointCount() < 2) {
    world->skipped.push_back(actor.Name() + ": actor without a trajectory of >= 2 waypoints");
    return;
  }
  const sdf::Trajectory& trajectory = *actor.TrajectoryByIndex(0);
  PedestrianRoute route;
  route.name = actor.Name();
  for (uint64_t k = 0; k < trajectory.WaypointCount(); ++k) {
    const ignition::math::Pose3d pose = trajectory.WaypointByIndex(k)->Pose();
    route.waypoints.emplace_back(pose.Pos().X(), pose.Pos().Y());
  }
  const double duration = trajectory.WaypointByIndex(trajectory.WaypointCount() - 1)->Time() -
                          trajectory.WaypointByIndex(0)->Time();
  // A loop that returns to its start lists the start twice; the route closes itself.
  const bool closed = (route.waypoints.back() - route.waypoints.front()).norm() < 1e-6;
  double length = 0.0;
  for (std::size_t k = 0; k + 1 < route.waypoints.size(); ++k) {
    length += (route.waypoints[k + 1] - route.waypoints[k]).norm();
  }
  if (closed) route.waypoints.pop_back();
  if (route.waypoints.size() < 2 || !(duration > 0.0) || !(length > 0.0)) {
    world->skipped.push_back(actor.Name() + ": actor trajectory has no length or no duration");
    return;
  }
  route.speed = length / duration;
  world->pedestrians.push_back(std::move(route));
}

}  // namespace

std::string withoutStateBlocks(const std::string& xml) {
  std::string out;
  out.reserve(xml.size());
  std::size_t from = 0;
  while (true) {
    std::size_t open = xml.find("<state", from);
    // "<state" must be the whole element name (not <statement>, say).
    while (open != std::string::npos && open + 6 < xml.size() && xml[open + 6] != '>' &&
           xml[open + 6] != ' ' && xml[open + 6] != '\t' && xml[open + 6] != '\n' &&
           xml[open + 6] != '/') {
      open = xml.find("<state", open + 6);
    }
    if (open == std::string::npos) break;
    const std::size_t tag_end = xml.find('>', open);
    if (tag_end == std::string::npos) break;
    std::size_t end = tag_end + 1;
    if (xml[tag_end - 1] != '/') {  // not <state/>
      const std::size_t close = xml.find("</state>", tag_end);
      if (close == std::string::npos) break;
      end = close + 8;
    }
    out.append(xml, from, open - from);
    from = end;
  }
  out.append(xml, from, std::string::npos);
  return out;
}

namespace {

/// Silences console_bridge (urdfdom's logger: sdformat falls back to the URDF parser on a file it
/// cannot read, which prints a stray "Could not find the 'robot' element" line) while it lives.
class QuietConsoleBridge {
 public:
  QuietConsoleBridge() : level_(console_bridge::getLogLevel()) {
    console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  }
  ~QuietConsoleBridge() { console_bridge::setLogLevel(level_); }
  QuietConsoleBridge(const QuietConsoleBridge&) = delete;
  QuietConsoleBridge& operator=(const QuietConsoleBridge&) = delete;

 private:
  console_bridge::LogLevel level_;
};

}  // namespace

World loadSdfWorld(const std::string& path, const std::vector<std::string>& model_path) {
  if (!fs::is_regular_file(path)) throw std::invalid_argument(path + ": no such file");
  std::vector<std::string> search = model_path;
  search.push_back(fs::path(path).parent_path().string());
  sdf::Console::Instance()->SetQuiet(true);
  sdf::ParserConfig config;
  for (const std::string& folder : search) config.AddURIPath("model://", folder);
  // Unresolved URIs come back as errors we report; without a callback sdformat prints its own.
  config.SetFindCallback([](const std::string&) { return std::string(); });
  // A world saved by Gazebo carries a <state> snapshot (poses, velocities, wrenches of every
  // link) that adds nothing static: its models already hold the poses. sdformat refuses some of
  // them (a "-nan" wrench of a nested model's link), so the block is dropped before parsing.
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  const std::string xml = text.str();
  const bool has_state = xml.find("<state") != std::string::npos;
  sdf::Root root;
  sdf::Errors errors;
  {
    const QuietConsoleBridge quiet;
    errors =
        has_state ? root.LoadSdfString(withoutStateBlocks(xml), config) : root.Load(path, config);
  }
  World world;
  world.name = path;
  for (const sdf::Error& error : errors) {
    // A missing <include> is the common case: sdformat names the URI in its message.
    world.skipped.push_back("sdformat: " + error.Message());
  }
  SdfWalker walker(search, &world);
  if (const sdf::World* sdf_world = root.WorldByIndex(0)) {
    world.name = sdf_world->Name();
    for (uint64_t m = 0; m < sdf_world->ModelCount(); ++m) {
      walker.model(*sdf_world->ModelByIndex(m), Eigen::Isometry3d::Identity(), "");
    }
    for (uint64_t a = 0; a < sdf_world->ActorCount(); ++a)
      addActor(*sdf_world->ActorByIndex(a), &world);
  } else if (const sdf::Model* model = root.Model()) {
    world.name = model->Name();
    walker.model(*model, Eigen::Isometry3d::Identity(), "");
  } else {
    std::string why = path + ": no <world> or <model> could be read";
    if (!errors.empty()) why += " (" + errors.front().Message() + ")";
    throw std::invalid_argument(why);
  }
  return world;
}

}  // namespace lidar_active_slam::sim
