#include "lidar_active_slam/sim/pedestrians.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <stdexcept>

namespace lidar_active_slam::sim {

std::vector<PedestrianRoute> loadPedestrianRoutes(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& error) {
    throw std::invalid_argument(path + ": " + error.what());
  }
  // operator[] on a scalar or list throws YAML::BadSubscript (found by fuzzing: a file "5").
  if (!root.IsMap()) throw std::invalid_argument(path + ": needs a list under 'pedestrians'");
  const YAML::Node list = root["pedestrians"];
  if (!list || !list.IsSequence()) {
    throw std::invalid_argument(path + ": needs a list under 'pedestrians'");
  }
  std::vector<PedestrianRoute> routes;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node entry = list[i];
    PedestrianRoute route;
    route.name = "pedestrian_" + std::to_string(i);
    const std::string where = path + ": pedestrian " + std::to_string(i);
    try {
      if (entry["name"]) route.name = entry["name"].as<std::string>();
      if (entry["speed"]) route.speed = entry["speed"].as<double>();
      if (entry["radius"]) route.radius = entry["radius"].as<double>();
      if (entry["height"]) route.height = entry["height"].as<double>();
      const YAML::Node points = entry["waypoints"];
      if (!points || !points.IsSequence()) throw std::invalid_argument("no waypoints list");
      for (const YAML::Node& point : points) {
        if (!point.IsSequence() || point.size() != 2) {
          throw std::invalid_argument("a waypoint is not [x, y]");
        }
        route.waypoints.emplace_back(point[0].as<double>(), point[1].as<double>());
      }
    } catch (const YAML::Exception& error) {
      throw std::invalid_argument(where + ": " + error.what());
    } catch (const std::invalid_argument& error) {
      throw std::invalid_argument(where + ": " + error.what());
    }
    if (route.waypoints.size() < 2) throw std::invalid_argument(where + ": needs >= 2 waypoints");
    if (!(route.speed >= 0.0 && route.speed < 10.0)) {
      throw std::invalid_argument(where + ": speed " + std::to_string(route.speed) +
                                  " is outside [0, 10) m/s");
    }
    for (const Eigen::Vector2d& point : route.waypoints) {
      if (!point.allFinite()) throw std::invalid_argument(where + ": a waypoint is not finite");
    }
    if (!(route.radius > 0.0 && route.height > 2.0 * route.radius && std::isfinite(route.height))) {
      throw std::invalid_argument(where + ": needs radius > 0 and height > 2 radius");
    }
    routes.push_back(std::move(route));
  }
  return routes;
}

Pedestrians::Pedestrians(std::vector<PedestrianRoute> routes) : routes_(std::move(routes)) {
  for (const PedestrianRoute& route : routes_) {
    double length = 0.0;
    for (std::size_t k = 0; k < route.waypoints.size(); ++k) {
      length += (route.waypoints[(k + 1) % route.waypoints.size()] - route.waypoints[k]).norm();
    }
    loop_length_.push_back(length);
  }
  reset();
}

void Pedestrians::reset() {
  walked_.assign(routes_.size(), 0.0);
  positions_.clear();
  for (std::size_t i = 0; i < routes_.size(); ++i) positions_.push_back(positionAt(i, 0.0));
}

void Pedestrians::advance(double dt) {
  for (std::size_t i = 0; i < routes_.size(); ++i) {
    walked_[i] += routes_[i].speed * dt;
    positions_[i] = positionAt(i, walked_[i]);
  }
}

Eigen::Vector2d Pedestrians::positionAt(std::size_t i, double distance) const {
  const std::vector<Eigen::Vector2d>& points = routes_[i].waypoints;
  if (loop_length_[i] <= 0.0) return points.front();
  double along = std::fmod(distance, loop_length_[i]);
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Eigen::Vector2d& a = points[k];
    const Eigen::Vector2d& b = points[(k + 1) % points.size()];
    const double segment = (b - a).norm();
    if (along <= segment && segment > 0.0) return a + (b - a) * (along / segment);
    along -= segment;
  }
  return points.front();
}

std::vector<Capsule> Pedestrians::capsules() const {
  std::vector<Capsule> result;
  for (std::size_t i = 0; i < routes_.size(); ++i) {
    const auto r = static_cast<float>(routes_[i].radius);
    const auto h = static_cast<float>(routes_[i].height);
    Capsule capsule;
    capsule.radius = r;
    capsule.bottom = Eigen::Vector3f(static_cast<float>(positions_[i].x()),
                                     static_cast<float>(positions_[i].y()), r);
    capsule.top = Eigen::Vector3f(capsule.bottom.x(), capsule.bottom.y(), h - r);
    result.push_back(capsule);
  }
  return result;
}

}  // namespace lidar_active_slam::sim
