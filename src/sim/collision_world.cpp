#include "lidar_active_slam/sim/collision_world.hpp"

#include <btBulletCollisionCommon.h>

#include <cmath>
#include <limits>

namespace lidar_active_slam::sim {

namespace {

// Collision groups: the robot (whose mask leaves out the ground) ignores the ground it drives on,
// while rays (cast as the robot group) see it.
constexpr int kGroundGroup = 1 << 6;
constexpr int kObstacleGroup = 1 << 7;
constexpr int kRobotGroup = 1 << 8;

btTransform toBullet(const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond q(pose.rotation());
  const Eigen::Vector3d t = pose.translation();
  return btTransform(btQuaternion(static_cast<btScalar>(q.x()), static_cast<btScalar>(q.y()),
                                  static_cast<btScalar>(q.z()), static_cast<btScalar>(q.w())),
                     btVector3(static_cast<btScalar>(t.x()), static_cast<btScalar>(t.y()),
                               static_cast<btScalar>(t.z())));
}

btScalar bt(double value) { return static_cast<btScalar>(value); }

/// Records the first penetrating contact of the robot's body.
struct FirstContact : btCollisionWorld::ContactResultCallback {
  const btCollisionObject* robot = nullptr;
  const btCollisionObject* other = nullptr;
  btScalar addSingleResult(btManifoldPoint& point, const btCollisionObjectWrapper* a, int, int,
                           const btCollisionObjectWrapper* b, int, int) override {
    if (point.getDistance() < 0 && other == nullptr) {
      other = a->getCollisionObject() == robot ? b->getCollisionObject() : a->getCollisionObject();
    }
    return 0;
  }
};

}  // namespace

struct CollisionWorld::Impl {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &configuration};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btTriangleIndexVertexArray>> mesh_arrays;
  std::vector<std::shared_ptr<const TriangleMesh>> meshes;
  std::vector<std::unique_ptr<btCollisionObject>> objects;
  std::vector<std::string> names;  // by user index of the objects
  std::vector<btCollisionObject*> people;
  btCollisionObject* robot = nullptr;
  double body_centre_z = 0.0;

  btCollisionObject* add(std::unique_ptr<btCollisionShape> shape, const btTransform& pose,
                         const std::string& name, int group, int mask) {
    auto object = std::make_unique<btCollisionObject>();
    object->setCollisionShape(shape.get());
    object->setWorldTransform(pose);
    object->setUserIndex(static_cast<int>(names.size()));
    names.push_back(name);
    world.addCollisionObject(object.get(), group, mask);
    shapes.push_back(std::move(shape));
    objects.push_back(std::move(object));
    return objects.back().get();
  }

  std::unique_ptr<btCollisionShape> meshShape(const std::shared_ptr<const TriangleMesh>& mesh) {
    meshes.push_back(mesh);
    auto array = std::make_unique<btTriangleIndexVertexArray>();
    btIndexedMesh part;
    part.m_numTriangles = static_cast<int>(mesh->triangles.size());
    part.m_triangleIndexBase = reinterpret_cast<const unsigned char*>(mesh->triangles.data());
    part.m_triangleIndexStride = static_cast<int>(sizeof(Eigen::Vector3i));
    part.m_numVertices = static_cast<int>(mesh->vertices.size());
    part.m_vertexBase = reinterpret_cast<const unsigned char*>(mesh->vertices.data());
    part.m_vertexStride = static_cast<int>(sizeof(Eigen::Vector3f));
    part.m_indexType = PHY_INTEGER;
    part.m_vertexType = PHY_FLOAT;
    array->addIndexedMesh(part, PHY_INTEGER);
    auto shape = std::make_unique<btBvhTriangleMeshShape>(array.get(), true);
    mesh_arrays.push_back(std::move(array));
    return shape;
  }
};

CollisionWorld::CollisionWorld(const World& world, const DriveConfig& body)
    : impl_(std::make_unique<Impl>()) {
  const int obstacle_mask = kRobotGroup;
  for (const WorldShape& shape : world.shapes) {
    const btTransform pose = toBullet(shape.pose);
    switch (shape.type) {
      case ShapeType::kBox:
        impl_->add(
            std::make_unique<btBoxShape>(btVector3(
                bt(0.5 * shape.size.x()), bt(0.5 * shape.size.y()), bt(0.5 * shape.size.z()))),
            pose, shape.name, kObstacleGroup, obstacle_mask);
        break;
      case ShapeType::kCylinder:
        impl_->add(std::make_unique<btCylinderShapeZ>(
                       btVector3(bt(shape.radius), bt(shape.radius), bt(0.5 * shape.length))),
                   pose, shape.name, kObstacleGroup, obstacle_mask);
        break;
      case ShapeType::kSphere:
        impl_->add(std::make_unique<btSphereShape>(bt(shape.radius)), pose, shape.name,
                   kObstacleGroup, obstacle_mask);
        break;
      case ShapeType::kPlane: {
        const Eigen::Vector3d n = shape.normal.normalized();
        impl_->add(std::make_unique<btStaticPlaneShape>(btVector3(bt(n.x()), bt(n.y()), bt(n.z())),
                                                        btScalar(0)),
                   pose, shape.name, kGroundGroup, kRobotGroup);
        continue;
      }
      case ShapeType::kMesh:
        if (!shape.mesh || shape.mesh->triangles.empty()) continue;
        impl_->add(impl_->meshShape(shape.mesh), pose, shape.name, kObstacleGroup, obstacle_mask);
        break;
    }
    ++static_count_;
  }
  for (const PedestrianRoute& route : world.pedestrians) {
    // btCapsuleShapeZ's height is the distance between the cap centres.
    const double core = std::max(0.0, route.height - 2.0 * route.radius);
    btTransform pose;
    pose.setIdentity();
    pose.setOrigin(btVector3(0, 0, bt(0.5 * route.height)));
    impl_->people.push_back(
        impl_->add(std::make_unique<btCapsuleShapeZ>(bt(route.radius), bt(core)), pose, route.name,
                   kObstacleGroup, obstacle_mask));
  }
  const double body_height = body.body_height - body.body_clearance;
  impl_->body_centre_z = body.body_clearance + 0.5 * body_height;
  btTransform robot_pose;
  robot_pose.setIdentity();
  impl_->robot =
      impl_->add(std::make_unique<btBoxShape>(btVector3(
                     bt(0.5 * body.body_length), bt(0.5 * body.body_width), bt(0.5 * body_height))),
                 robot_pose, "robot", kRobotGroup, kObstacleGroup);
  impl_->world.updateAabbs();
}

CollisionWorld::~CollisionWorld() {
  for (auto& object : impl_->objects) impl_->world.removeCollisionObject(object.get());
}

void CollisionWorld::setPedestrians(const std::vector<Eigen::Vector2d>& positions) {
  for (std::size_t i = 0; i < impl_->people.size() && i < positions.size(); ++i) {
    btTransform pose = impl_->people[i]->getWorldTransform();
    pose.setOrigin(btVector3(bt(positions[i].x()), bt(positions[i].y()), pose.getOrigin().z()));
    impl_->people[i]->setWorldTransform(pose);
    impl_->world.updateSingleAabb(impl_->people[i]);
  }
}

std::string CollisionWorld::robotContact(const Pose2& pose) const {
  btTransform transform;
  transform.setIdentity();
  transform.setOrigin(btVector3(bt(pose.x), bt(pose.y), bt(impl_->body_centre_z)));
  transform.setRotation(btQuaternion(btVector3(0, 0, 1), bt(pose.yaw)));
  impl_->robot->setWorldTransform(transform);
  impl_->world.updateSingleAabb(impl_->robot);
  FirstContact contact;
  contact.robot = impl_->robot;
  contact.m_collisionFilterGroup = kRobotGroup;
  contact.m_collisionFilterMask = kObstacleGroup;
  impl_->world.contactTest(impl_->robot, contact);
  if (contact.other == nullptr) return "";
  return impl_->names[static_cast<std::size_t>(contact.other->getUserIndex())];
}

double CollisionWorld::rayTest(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                               std::string* hit_name) const {
  const btVector3 a(bt(from.x()), bt(from.y()), bt(from.z()));
  const btVector3 b(bt(to.x()), bt(to.y()), bt(to.z()));
  btCollisionWorld::ClosestRayResultCallback result(a, b);
  result.m_collisionFilterGroup = kRobotGroup;
  result.m_collisionFilterMask = kObstacleGroup | kGroundGroup;
  impl_->world.rayTest(a, b, result);
  if (!result.hasHit()) return std::numeric_limits<double>::infinity();
  if (hit_name != nullptr) {
    *hit_name = impl_->names[static_cast<std::size_t>(result.m_collisionObject->getUserIndex())];
  }
  return static_cast<double>(result.m_closestHitFraction) * (to - from).norm();
}

}  // namespace lidar_active_slam::sim
