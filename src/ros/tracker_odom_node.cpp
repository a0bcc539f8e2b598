#include "asc_fish/ros/tracker_odom_node.h"

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <tf2/exceptions.h>

#include <cmath>
#include <sstream>

#include "asc_fish/ros/fish_state_msgs.h"
#include "asc_fish/ros/param_reader.h"

namespace asc_fish {
namespace {

// A quaternion whose norm is this far from 1 is no rotation (a bridge that sends zeros).
constexpr double kQuaternionNormTolerance = 0.05;
// Stamps of the last accepted poses: more than a window's worth at any tracker rate in use.
constexpr std::size_t kRecentStamps = 256;

}  // namespace

TrackerOdomConfig TrackerOdomNode::readConfig(const ros::NodeHandle& pnh) {
  const ParamReader r(pnh);
  TrackerOdomConfig c;
  const std::string source = r.get<std::string>("source", "pose");
  if (source != "pose" && source != "tf") r.reject("source", "= '" + source + "' is neither 'pose' nor 'tf'");
  c.from_tf = source == "tf";
  c.tf_parent = r.get<std::string>("tf_parent", c.tf_parent);
  if (c.tf_parent.empty()) r.reject("tf_parent", "is empty");
  if (c.from_tf) {
    c.tf_child = r.get<std::string>("tf_child", "");
    if (c.tf_child.empty()) r.reject("tf_child", "is required with ~source:=tf (the tracked frame)");
  }
  c.tf_rate = r.inRange("tf_rate", c.tf_rate, 0.1, 1000.0);
  c.world_frame = r.get<std::string>("world_frame", c.world_frame);
  if (c.world_frame.empty()) r.reject("world_frame", "is empty");
  c.child_frame = r.get<std::string>("child_frame", c.child_frame);
  if (c.child_frame.empty()) r.reject("child_frame", "is empty");
  PoseTrackerOptions& f = c.filter;
  f.marker.x = r.inRange("marker_x", 0.0, -1.0, 1.0);
  f.marker.y = r.inRange("marker_y", 0.0, -1.0, 1.0);
  f.marker.yaw = r.inRange("marker_yaw", 0.0, -M_PI, M_PI);
  f.window = r.inRange("window", f.window, 0.01, 5.0);
  f.fit_order = r.intInRange("fit_order", f.fit_order, 1, 2);
  f.delay = r.inRange("delay", f.delay, 0.0, f.window);
  f.max_speed = r.inRange("max_speed", f.max_speed, 0.01, 20.0);
  f.max_yaw_rate = r.inRange("max_yaw_rate", f.max_yaw_rate, 0.1, 200.0);
  f.position_tolerance = r.inRange("position_tolerance", f.position_tolerance, 0.0, 1.0);
  f.yaw_tolerance = r.inRange("yaw_tolerance", f.yaw_tolerance, 0.0, M_PI);
  f.timeout = r.inRange("timeout", f.timeout, 0.01, 60.0);
  f.acquire_poses = r.intInRange("acquire_poses", f.acquire_poses, 2, 100);
  c.diagnostics_period = r.inRange("diagnostics_period", c.diagnostics_period, 0.05, 60.0);
  r.refuseIfAny();
  return c;
}

TrackerOdomNode::TrackerOdomNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : config_(readConfig(pnh)), tracker_(config_.filter), nh_(nh) {
  odom_pub_ = nh_.advertise<nav_msgs::Odometry>("fish/odom", 10);
  diag_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  if (config_.from_tf) {
    tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh_);
    tf_timer_ = nh_.createWallTimer(ros::WallDuration(1.0 / config_.tf_rate), &TrackerOdomNode::onTf, this);
    ROS_INFO("tracker_odom: %s from tf %s -> %s at %.0f Hz", odom_pub_.getTopic().c_str(), config_.tf_parent.c_str(),
             config_.tf_child.c_str(), config_.tf_rate);
  } else {
    pose_sub_ = nh_.subscribe("fish/tracker_pose", 20, &TrackerOdomNode::onPose, this);
    ROS_INFO("tracker_odom: %s from %s", odom_pub_.getTopic().c_str(), pose_sub_.getTopic().c_str());
  }
  // Wall timers: a dropout is found and reported even when the clock stands still.
  expire_timer_ = nh_.createWallTimer(ros::WallDuration(0.05), &TrackerOdomNode::onExpire, this);
  diag_timer_ =
      nh_.createWallTimer(ros::WallDuration(config_.diagnostics_period), &TrackerOdomNode::onDiagnostics, this);
}

void TrackerOdomNode::onPose(const geometry_msgs::PoseStamped::ConstPtr& msg) { handle(msg->header.stamp, msg->pose); }

void TrackerOdomNode::onTf(const ros::WallTimerEvent&) {
  geometry_msgs::TransformStamped t;
  try {
    t = tf_buffer_->lookupTransform(config_.tf_parent, config_.tf_child, ros::Time(0));
    tf_error_.clear();
  } catch (const tf2::TransformException& e) {
    // No transform is no pose: the timeout turns it into a dropout, named there.
    tf_error_ = e.what();
    ROS_WARN_THROTTLE(5.0, "tracker_odom: no %s -> %s: %s", config_.tf_parent.c_str(), config_.tf_child.c_str(),
                      e.what());
    return;
  }
  // Lookups are faster than the tracker: the same transform again is no new pose.
  if (t.header.stamp == last_tf_stamp_) return;
  last_tf_stamp_ = t.header.stamp;
  geometry_msgs::Pose p;
  p.position.x = t.transform.translation.x;
  p.position.y = t.transform.translation.y;
  p.position.z = t.transform.translation.z;
  p.orientation = t.transform.rotation;
  handle(t.header.stamp, p);
}

void TrackerOdomNode::checkClock() {
  const ros::Time now = ros::Time::now();
  if (now < last_now_) {
    ROS_WARN("tracker_odom: the clock went back (%.3f s -> %.3f s): the track starts again", last_now_.toSec(),
             now.toSec());
    tracker_.reset();
    recent_stamps_.clear();
    last_tf_stamp_ = ros::Time();
  }
  last_now_ = now;
}

void TrackerOdomNode::handle(const ros::Time& stamp, const geometry_msgs::Pose& pose) {
  checkClock();
  const auto& q = pose.orientation;
  const double norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  const bool was_valid = tracker_.valid();
  PoseTracker::Result r;
  if (std::isfinite(norm) && std::abs(norm - 1.0) > kQuaternionNormTolerance) {
    std::ostringstream d;
    d << "quaternion of norm " << norm;
    tracker_.reject(PoseRejection::kBadOrientation, d.str());
    r.rejection = PoseRejection::kBadOrientation;
  } else {
    // A NaN anywhere makes the pose non-finite; the core names it.
    const double yaw = std::isfinite(norm) ? yawOf(q) : norm;
    r = tracker_.add(StampedPose{stamp.toSec(), Pose2D{pose.position.x, pose.position.y, yaw}});
  }
  if (r.rejection != PoseRejection::kNone) {
    ROS_WARN_THROTTLE(1.0, "tracker_odom: pose refused, %s (%zu refused so far)", tracker_.lastReason().c_str(),
                      tracker_.counts().rejected);
  }
  if (!was_valid && tracker_.valid()) {
    ROS_INFO("tracker_odom: tracking (acquired from %d agreeing poses): publishing %s", config_.filter.acquire_poses,
             odom_pub_.getTopic().c_str());
  } else if (was_valid && !tracker_.valid()) {
    ROS_WARN("tracker_odom: %s: %s stops until the pose is re-acquired", tracker_.lastReason().c_str(),
             odom_pub_.getTopic().c_str());
  }
  if (r.rejection == PoseRejection::kNone) {
    recent_stamps_.push_back(stamp);
    if (recent_stamps_.size() > kRecentStamps) recent_stamps_.pop_front();
  }
  if (!r.estimate) return;
  // The estimate is of a recent pose (~delay): stamped with that pose's own stamp, to the nanosecond.
  ros::Time at = ros::Time(r.estimate->time);
  for (const ros::Time& t : recent_stamps_) {
    if (t.toSec() == r.estimate->time) at = t;
  }
  last_pose_stamp_ = at;
  odom_pub_.publish(odometryOf(*r.estimate, at, config_.world_frame, config_.child_frame));
  ++published_;
}

void TrackerOdomNode::onExpire(const ros::WallTimerEvent&) {
  checkClock();
  if (tracker_.expire(ros::Time::now().toSec())) {
    ROS_WARN("tracker_odom: %s: %s stops until the pose is re-acquired", tracker_.lastReason().c_str(),
             odom_pub_.getTopic().c_str());
  }
}

void TrackerOdomNode::onDiagnostics(const ros::WallTimerEvent&) {
  diagnostic_msgs::DiagnosticArray arr;
  arr.header.stamp = ros::Time::now();
  diagnostic_msgs::DiagnosticStatus st;
  st.name = ros::this_node::getName();
  st.hardware_id = config_.from_tf ? config_.tf_parent + " -> " + config_.tf_child : pose_sub_.getTopic();
  const PoseTrackerCounts& c = tracker_.counts();
  if (tracker_.valid()) {
    st.level = diagnostic_msgs::DiagnosticStatus::OK;
    st.message = "tracking";
  } else if (c.acquisitions == 0 && c.dropouts == 0) {
    st.level = diagnostic_msgs::DiagnosticStatus::WARN;
    st.message = "waiting for the first poses" + (tf_error_.empty() ? std::string() : ": " + tf_error_);
  } else {
    st.level = diagnostic_msgs::DiagnosticStatus::ERROR;
    st.message = "no estimate, " + tracker_.lastReason();
  }
  const auto add = [&st](const std::string& k, const std::string& v) {
    diagnostic_msgs::KeyValue kv;
    kv.key = k;
    kv.value = v;
    st.values.push_back(kv);
  };
  add("valid", tracker_.valid() ? "true" : "false");
  add("accepted", std::to_string(c.accepted));
  add("published", std::to_string(published_));
  add("rejected", std::to_string(c.rejected));
  add("outliers", std::to_string(c.outliers));
  add("dropouts", std::to_string(c.dropouts));
  add("acquisitions", std::to_string(c.acquisitions));
  for (std::size_t i = 1; i < kNumPoseRejections; ++i) {
    add(std::string("rejected_") + rejectionName(static_cast<PoseRejection>(i)), std::to_string(c.by_reason[i]));
  }
  add("last_reason", tracker_.lastReason());
  add("last_pose_stamp", std::to_string(last_pose_stamp_.toSec()));
  arr.status.push_back(st);
  diag_pub_.publish(arr);
}

}  // namespace asc_fish
