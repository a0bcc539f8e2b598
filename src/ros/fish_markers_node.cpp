#include "asc_fish/ros/fish_markers_node.h"

#include <cmath>

#include "asc_fish/ros/param_reader.h"

namespace asc_fish {
namespace {

const char* const kLinkFrames[] = {"head", "link1", "link2", "link3", "link4"};
// Link widths for drawing (m): the head and trunk broad, the tail thin.
const double kLinkWidths[] = {0.07, 0.05, 0.045, 0.035, 0.02};

std_msgs::ColorRGBA color(float r, float g, float b, float a) {
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

}  // namespace

FishMarkersConfig FishMarkersNode::readConfig(const ros::NodeHandle& pnh) {
  ParamReader p(pnh);
  FishMarkersConfig c;
  c.world_frame = p.get<std::string>("world_frame", c.world_frame);
  if (c.world_frame.empty()) p.reject("world_frame", "is empty");
  c.frame_prefix = p.get<std::string>("frame_prefix", c.frame_prefix);
  c.rate = p.inRange("rate", c.rate, 1e-3, 100.0);
  c.trail_length = p.intInRange("trail_length", c.trail_length, 0, 1000000);
  c.reach_radius = p.inRange("reach_radius", c.reach_radius, 1e-6, 10.0);
  c.link_lengths = p.get<std::vector<double>>("link_lengths", c.link_lengths);
  if (c.link_lengths.size() != 5) {
    p.reject("link_lengths", "has " + std::to_string(c.link_lengths.size()) + " values, needs 5 (head, link1..link4)");
  }
  for (std::size_t i = 0; i < c.link_lengths.size(); ++i) {
    const double l = c.link_lengths[i];
    if (!(l > 0.0 && l <= 2.0)) {
      p.reject("link_lengths", "[" + std::to_string(i) + "] = " + std::to_string(l) + " is out of range (0, 2]");
    }
  }
  p.refuseIfAny();
  return c;
}

FishMarkersNode::FishMarkersNode(ros::NodeHandle nh, ros::NodeHandle pnh) : config_(readConfig(pnh)) {
  pub_ = pnh.advertise<visualization_msgs::MarkerArray>("markers", 1);
  odom_sub_ = nh.subscribe("fish/odom", 50, &FishMarkersNode::onOdom, this);
  target_sub_ = nh.subscribe("fish/target", 5, &FishMarkersNode::onTarget, this);
  timer_ = nh.createTimer(ros::Duration(1.0 / config_.rate), &FishMarkersNode::onTimer, this);
}

bool FishMarkersNode::finite(const geometry_msgs::Point& p, const char* what) {
  if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) return true;
  ++rejected_;
  ROS_WARN_THROTTLE(5.0, "fish_markers: %s with a non-finite position ignored (%lu so far)", what,
                    static_cast<unsigned long>(rejected_));
  return false;
}

void FishMarkersNode::onOdom(const nav_msgs::Odometry::ConstPtr& msg) {
  const auto& p = msg->pose.pose.position;
  std::lock_guard<std::mutex> l(mutex_);
  if (!finite(p, "odometry") || config_.trail_length == 0) return;
  trail_.push_back(p);
  while (static_cast<int>(trail_.size()) > config_.trail_length) trail_.pop_front();
}

void FishMarkersNode::onTarget(const geometry_msgs::PointStamped::ConstPtr& msg) {
  std::lock_guard<std::mutex> l(mutex_);
  if (!finite(msg->point, "target")) return;
  target_ = *msg;
  if (target_->header.frame_id.empty()) target_->header.frame_id = config_.world_frame;
}

void FishMarkersNode::onTimer(const ros::TimerEvent&) {
  visualization_msgs::MarkerArray out;
  const ros::Time stamp;  // zero: RViz draws each marker with the latest transform of its frame
  for (int i = 0; i < 5; ++i) {
    visualization_msgs::Marker m;
    m.header.frame_id = config_.frame_prefix + kLinkFrames[i];
    m.header.stamp = stamp;
    m.ns = "links";
    m.id = i;
    m.type = visualization_msgs::Marker::CUBE;
    m.action = visualization_msgs::Marker::ADD;
    m.frame_locked = true;
    // Each link extends backwards (-x) from its frame at the front joint.
    m.pose.position.x = -0.5 * config_.link_lengths[i];
    m.pose.orientation.w = 1.0;
    m.scale.x = config_.link_lengths[i];
    m.scale.y = kLinkWidths[i];
    m.scale.z = 0.02;
    m.color = i % 2 ? color(0.95f, 0.6f, 0.2f, 1.0f) : color(0.85f, 0.45f, 0.15f, 1.0f);
    out.markers.push_back(m);
  }
  std::lock_guard<std::mutex> l(mutex_);
  if (target_) {
    visualization_msgs::Marker t;
    t.header.frame_id = target_->header.frame_id;
    t.header.stamp = stamp;
    t.ns = "target";
    t.id = 0;
    t.type = visualization_msgs::Marker::SPHERE;
    t.action = visualization_msgs::Marker::ADD;
    t.pose.position = target_->point;
    t.pose.orientation.w = 1.0;
    t.scale.x = t.scale.y = t.scale.z = 0.08;
    t.color = color(0.9f, 0.1f, 0.1f, 1.0f);
    out.markers.push_back(t);
    visualization_msgs::Marker r = t;  // the reach radius: a flat disc
    r.ns = "reach";
    r.type = visualization_msgs::Marker::CYLINDER;
    r.scale.x = r.scale.y = 2.0 * config_.reach_radius;
    r.scale.z = 0.002;
    r.color = color(0.9f, 0.1f, 0.1f, 0.25f);
    out.markers.push_back(r);
  }
  if (trail_.size() >= 2) {
    visualization_msgs::Marker p;
    p.header.frame_id = config_.world_frame;
    p.header.stamp = stamp;
    p.ns = "trail";
    p.id = 0;
    p.type = visualization_msgs::Marker::LINE_STRIP;
    p.action = visualization_msgs::Marker::ADD;
    p.pose.orientation.w = 1.0;
    p.scale.x = 0.005;
    p.color = color(1.0f, 1.0f, 1.0f, 0.8f);
    p.points.assign(trail_.begin(), trail_.end());
    out.markers.push_back(p);
  }
  pub_.publish(out);
}

}  // namespace asc_fish
