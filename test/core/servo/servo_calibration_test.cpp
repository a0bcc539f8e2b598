#include "asc_fish/core/servo/servo_calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace asc_fish {
namespace {

ServoCalibration::Channels channels() {
  ServoCalibration::Channels c;
  for (int j = 0; j < kNumJoints; ++j) {
    c[j].channel = j;
    c[j].centre_us = 1500.0;
    c[j].us_per_rad = 1000.0;
    c[j].direction = 1;
  }
  c[1].direction = -1;
  c[2].centre_us = 1400.0;
  c[3].channel = 7;
  return c;
}

TEST(ServoCalibration, AngleToQuarterMicroseconds) {
  const ServoCalibration cal(channels());
  EXPECT_EQ(cal.toTarget(0, 0.0), 6000);
  EXPECT_EQ(cal.toTarget(0, 0.1), 6400);   // 1600 us
  EXPECT_EQ(cal.toTarget(1, 0.1), 5600);   // reversed: 1400 us
  EXPECT_EQ(cal.toTarget(2, -0.2), 4800);  // 1400 - 200 us
  EXPECT_EQ(cal.toTarget(0, 0.00001), 6000);  // 0.01 us rounds to the nearest quarter
  EXPECT_EQ(cal.toTarget(0, 0.0002), 6001);
}

TEST(ServoCalibration, PulseIsClampedToTheServoRangeAndNanGivesCentre) {
  const ServoCalibration cal(channels());
  EXPECT_EQ(cal.toTarget(0, 10.0), 2500 * 4);
  EXPECT_EQ(cal.toTarget(0, -10.0), 500 * 4);
  EXPECT_EQ(cal.toTarget(0, std::numeric_limits<double>::quiet_NaN()), 6000);
  EXPECT_EQ(cal.toTarget(0, std::numeric_limits<double>::infinity()), 6000);
}

TEST(ServoCalibration, RoundTripThroughTheReportedPosition) {
  const ServoCalibration cal(channels());
  for (int j = 0; j < kNumJoints; ++j) {
    for (double a = -0.8; a <= 0.8; a += 0.013) {
      // One quarter microsecond is 0.25e-3 rad here; rounding is at most half of it.
      EXPECT_NEAR(cal.toAngle(j, cal.toTarget(j, a)), a, 0.125e-3 + 1e-12) << j << " " << a;
    }
  }
  EXPECT_DOUBLE_EQ(cal.toAngle(1, 5600), 0.1);
}

TEST(ServoCalibration, PlausibleRejectsServoOff) {
  const ServoCalibration cal(channels());
  EXPECT_FALSE(cal.plausible(0, 0));
  EXPECT_TRUE(cal.plausible(0, 6000));
  EXPECT_FALSE(cal.plausible(0, 2400 * 4 + 4 * 200));
}

TEST(ServoCalibration, BadChannelsAreRefusedWithTheJointAndField) {
  const auto refused = [](const ServoCalibration::Channels& c, const std::string& words) {
    const std::string err = ServoCalibration::validate(c);
    EXPECT_NE(err.find(words), std::string::npos) << "'" << err << "' should contain " << words;
    EXPECT_THROW(ServoCalibration{c}, std::invalid_argument);
  };
  // channels() with one field of joint i set to v.
  const auto with = [](int i, auto ServoChannelCalibration::*field, auto v) {
    auto c = channels();
    c[i].*field = v;
    return c;
  };
  EXPECT_EQ(ServoCalibration::validate(channels()), "");
  refused(with(2, &ServoChannelCalibration::channel, 24), "channel of joint3");
  refused(with(3, &ServoChannelCalibration::channel, 0), "already used by joint1");
  refused(with(0, &ServoChannelCalibration::us_per_rad, -5.0), "us_per_rad of joint1");
  refused(with(1, &ServoChannelCalibration::direction, 0), "direction of joint2");
  refused(with(1, &ServoChannelCalibration::centre_us, 3000.0), "centre_us of joint2");
  refused(with(0, &ServoChannelCalibration::max_us, 5000.0), "pulse range of joint1");
}

}  // namespace
}  // namespace asc_fish
