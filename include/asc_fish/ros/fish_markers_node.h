#pragma once
// fish_markers: RViz markers for the fish and its task. It only translates: each link is drawn in
// its own tf frame (fish/head, fish/link1..4 from the simulator), so RViz poses it; the target
// (fish/target) is a sphere with the reach radius around it, and the nose's path (fish/odom) a
// line strip. One timer publishes the MarkerArray on ~markers.
#include <geometry_msgs/PointStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace asc_fish {

struct FishMarkersConfig {
  std::string world_frame = "world";
  std::string frame_prefix = "fish/";
  double rate = 10.0;                                               // Hz, (0, 100]
  int trail_length = 2000;                                          // odometry points kept, [0, 1e6]
  double reach_radius = 0.1;                                        // m, (0, 10]
  std::vector<double> link_lengths{0.291, 0.062, 0.062, 0.062, 0.137};  // head first, each (0, 2]
};

class FishMarkersNode {
 public:
  FishMarkersNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  void run() { ros::spin(); }

  static FishMarkersConfig readConfig(const ros::NodeHandle& pnh);

 private:
  void onOdom(const nav_msgs::Odometry::ConstPtr& msg);
  void onTarget(const geometry_msgs::PointStamped::ConstPtr& msg);
  // False (counted in rejected_, warned) for a position with a NaN or inf; caller holds mutex_.
  bool finite(const geometry_msgs::Point& p, const char* what);
  void onTimer(const ros::TimerEvent&);

  FishMarkersConfig config_;
  ros::Publisher pub_;
  ros::Subscriber odom_sub_, target_sub_;
  ros::Timer timer_;
  std::mutex mutex_;
  std::deque<geometry_msgs::Point> trail_;
  std::optional<geometry_msgs::PointStamped> target_;
  uint64_t rejected_ = 0;
};

}  // namespace asc_fish
