// fish_markers: links drawn in their tf frames, the target where /fish/target says, the nose's
// trail from /fish/odom, and a non-finite target ignored.
#include <geometry_msgs/PointStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include <limits>
#include <mutex>

#include "rostest_support.h"

namespace {

struct Last {
  std::mutex m;
  visualization_msgs::MarkerArray msg;
  int count = 0;
  void on(const visualization_msgs::MarkerArray& a) {
    std::lock_guard<std::mutex> l(m);
    msg = a;
    ++count;
  }
  const visualization_msgs::Marker* find(const std::string& ns, int id) {
    for (const auto& mk : msg.markers) {
      if (mk.ns == ns && mk.id == id) return &mk;
    }
    return nullptr;
  }
};

using asc_fish::test::waitFor;

geometry_msgs::PointStamped target(double x, double y) {
  geometry_msgs::PointStamped t;
  t.header.frame_id = "world";
  t.point.x = x;
  t.point.y = y;
  return t;
}

}  // namespace

TEST(FishMarkers, LinksTargetAndTrail) {
  ros::NodeHandle nh;
  Last last;
  auto sub = nh.subscribe("/fish_markers/markers", 5, &Last::on, &last);
  auto target_pub = nh.advertise<geometry_msgs::PointStamped>("/fish/target", 1, true);
  auto odom_pub = nh.advertise<nav_msgs::Odometry>("/fish/odom", 10);
  ASSERT_TRUE(waitFor([&] { return odom_pub.getNumSubscribers() > 0 && target_pub.getNumSubscribers() > 0; }, 10.0));
  target_pub.publish(target(4.0, -1.0));
  for (int k = 0; k < 5; ++k) {
    nav_msgs::Odometry o;
    o.header.frame_id = "world";
    o.pose.pose.position.x = 0.1 * k;
    o.pose.pose.orientation.w = 1.0;
    odom_pub.publish(o);
    ros::WallDuration(0.02).sleep();
  }
  ASSERT_TRUE(waitFor([&] {
    std::lock_guard<std::mutex> l(last.m);
    const auto* trail = last.find("trail", 0);
    return last.find("target", 0) && trail && trail->points.size() == 5;
  }, 10.0));

  std::lock_guard<std::mutex> l(last.m);
  const char* frames[] = {"fish/head", "fish/link1", "fish/link2", "fish/link3", "fish/link4"};
  const double lengths[] = {0.291, 0.062, 0.062, 0.062, 0.137};
  for (int i = 0; i < 5; ++i) {
    const auto* link = last.find("links", i);
    ASSERT_NE(link, nullptr) << i;
    EXPECT_EQ(link->header.frame_id, frames[i]);
    EXPECT_NEAR(link->scale.x, lengths[i], 1e-12);
    EXPECT_NEAR(link->pose.position.x, -0.5 * lengths[i], 1e-12);  // behind the front joint
  }
  const auto* t = last.find("target", 0);
  EXPECT_EQ(t->header.frame_id, "world");
  EXPECT_DOUBLE_EQ(t->pose.position.x, 4.0);
  EXPECT_DOUBLE_EQ(t->pose.position.y, -1.0);
  const auto* reach = last.find("reach", 0);
  ASSERT_NE(reach, nullptr);
  EXPECT_NEAR(reach->scale.x, 2 * 0.25, 1e-12);  // reach_radius 0.25 from the .test
  EXPECT_DOUBLE_EQ(last.find("trail", 0)->points.back().x, 0.4);
}

TEST(FishMarkers, NonFiniteTargetIsIgnored) {
  ros::NodeHandle nh;
  Last last;
  auto sub = nh.subscribe("/fish_markers/markers", 5, &Last::on, &last);
  auto target_pub = nh.advertise<geometry_msgs::PointStamped>("/fish/target", 1, true);
  ASSERT_TRUE(waitFor([&] { return target_pub.getNumSubscribers() > 0; }, 10.0));
  target_pub.publish(target(2.0, 3.0));
  ASSERT_TRUE(waitFor([&] {
    std::lock_guard<std::mutex> l(last.m);
    const auto* t = last.find("target", 0);
    return t && t->pose.position.x == 2.0;
  }, 10.0));
  target_pub.publish(target(std::numeric_limits<double>::quiet_NaN(), 1.0));
  ros::WallDuration(0.5).sleep();  // several timer periods
  {
    std::lock_guard<std::mutex> l(last.m);
    last.count = 0;
  }
  ASSERT_TRUE(waitFor([&] {
    std::lock_guard<std::mutex> l(last.m);
    return last.count >= 2;
  }, 10.0));
  std::lock_guard<std::mutex> l(last.m);
  EXPECT_DOUBLE_EQ(last.find("target", 0)->pose.position.x, 2.0);
  EXPECT_DOUBLE_EQ(last.find("target", 0)->pose.position.y, 3.0);
}

int main(int argc, char** argv) { return asc_fish::test::rostestMain(argc, argv, "fish_markers_test", 2); }
