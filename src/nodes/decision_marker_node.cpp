// decision_marker_node: the policy's current decision as rviz markers in base_link: an arrow
// along the commanded arc (linear speed, angular rate over the next second) and a text with the
// chosen actions, whether beta-consistency held the turn, and the inference time.
#include <cmath>
#include <cstdio>
#include <string>

#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include "lidar_active_slam/PolicyDecision.h"

namespace lidar_active_slam {

class DecisionMarkers {
 public:
  DecisionMarkers(ros::NodeHandle& nh, const ros::NodeHandle& private_nh) {
    std::string decision_topic = "/active_slam/decision";
    std::string marker_topic = "/active_slam/decision_marker";
    private_nh.param("decision_topic", decision_topic, decision_topic);
    private_nh.param("marker_topic", marker_topic, marker_topic);
    private_nh.param("base_frame", base_frame_, base_frame_);
    publisher_ = nh.advertise<visualization_msgs::MarkerArray>(marker_topic, 2);
    subscriber_ = nh.subscribe(decision_topic, 5, &DecisionMarkers::onDecision, this);
  }

 private:
  void onDecision(const PolicyDecision::ConstPtr& msg) {
    visualization_msgs::MarkerArray markers;
    visualization_msgs::Marker arc;
    arc.header.frame_id = base_frame_;
    arc.header.stamp = ros::Time(0);  // drawn at the latest base_link pose
    arc.ns = "decision";
    arc.id = 0;
    arc.type = visualization_msgs::Marker::LINE_STRIP;
    arc.action = visualization_msgs::Marker::ADD;
    arc.pose.orientation.w = 1.0;
    arc.scale.x = 0.08;
    arc.color.a = 1.0;
    arc.color.r = msg->kept_previous_turn ? 1.0f : 0.1f;  // orange while eq. 7 holds the turn
    arc.color.g = msg->kept_previous_turn ? 0.6f : 0.9f;
    arc.color.b = 0.1f;
    arc.lifetime = ros::Duration(1.0);
    // Where the executed command takes the robot over one second, in 10 steps.
    double x = 0.0, y = 0.0, heading = 0.0;
    for (int i = 0; i <= 10; ++i) {
      geometry_msgs::Point p;
      p.x = x;
      p.y = y;
      p.z = 0.4;
      arc.points.push_back(p);
      x += 0.1 * msg->linear_velocity * std::cos(heading);
      y += 0.1 * msg->linear_velocity * std::sin(heading);
      heading += 0.1 * msg->angular_velocity;
    }
    markers.markers.push_back(arc);
    visualization_msgs::Marker text = arc;
    text.id = 1;
    text.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    text.points.clear();
    text.pose.position.z = 1.2;
    text.scale.x = text.scale.y = 0.0;
    text.scale.z = 0.3;
    text.color.r = text.color.g = text.color.b = 1.0f;
    char line[160];
    std::snprintf(line, sizeof(line), "v %.2f m/s  w %+.2f rad/s%s%s  %.1f ms",
                  msg->linear_velocity, msg->angular_velocity,
                  msg->kept_previous_turn ? "  (turn kept)" : "",
                  msg->speed_capped ? "  (capped)" : "", msg->inference_time_ms);
    text.text = line;
    markers.markers.push_back(text);
    publisher_.publish(markers);
  }

  std::string base_frame_ = "base_link";
  ros::Publisher publisher_;
  ros::Subscriber subscriber_;
};

}  // namespace lidar_active_slam

int main(int argc, char** argv) {
  ros::init(argc, argv, "decision_marker_node");
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  lidar_active_slam::DecisionMarkers markers(nh, private_nh);
  ros::spin();
  return 0;
}
