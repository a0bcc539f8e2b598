#include "asc_fish/core/servo/maestro_protocol.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace asc_fish {
namespace maestro {
namespace {

using B = Bytes;

// The user's guide example: Set Target channel 2 to 1500 us = 6000 qus = 0x1770
// -> 0x84, 0x02, 0x70, 0x2E.
TEST(MaestroProtocol, SetTargetMatchesTheGuideExample) {
  EXPECT_EQ(setTarget(2, 6000), (B{0x84, 0x02, 0x70, 0x2E}));
}

TEST(MaestroProtocol, SetTargetSplitsFourteenBitsIntoTwoSevenBitBytes) {
  EXPECT_EQ(setTarget(0, 0), (B{0x84, 0x00, 0x00, 0x00}));
  EXPECT_EQ(setTarget(23, 0x3FFF), (B{0x84, 23, 0x7F, 0x7F}));
  EXPECT_EQ(setTarget(5, 0x0080), (B{0x84, 5, 0x00, 0x01}));
  EXPECT_EQ(setTarget(1, 4000), (B{0x84, 1, 0x20, 0x1F}));  // 1000 us
  for (std::uint16_t v = 0; v <= kMaxDataValue; v += 7) {
    const B b = setTarget(3, v);
    ASSERT_EQ(b[2] & 0x80, 0);  // data bytes never look like commands
    ASSERT_EQ(b[3] & 0x80, 0);
    ASSERT_EQ(b[2] | (b[3] << 7), v);
  }
}

TEST(MaestroProtocol, OtherCommands) {
  EXPECT_EQ(setSpeed(5, 140), (B{0x87, 0x05, 0x0C, 0x01}));
  EXPECT_EQ(setAcceleration(4, 255), (B{0x89, 0x04, 0x7F, 0x01}));
  EXPECT_EQ(getPosition(7), (B{0x90, 0x07}));
  EXPECT_EQ(getErrors(), (B{0xA1}));
  EXPECT_EQ(goHome(), (B{0xA2}));
}

TEST(MaestroProtocol, OutOfRangeArgumentsThrow) {
  EXPECT_THROW(setTarget(24, 6000), std::invalid_argument);
  EXPECT_THROW(setTarget(-1, 6000), std::invalid_argument);
  EXPECT_THROW(setTarget(0, 0x4000), std::invalid_argument);
  EXPECT_THROW(setSpeed(0, 0xFFFF), std::invalid_argument);
  EXPECT_THROW(setAcceleration(0, 256), std::invalid_argument);
  EXPECT_THROW(getPosition(30), std::invalid_argument);
}

TEST(MaestroProtocol, RepliesAreLowByteFirst) {
  EXPECT_EQ(decodeReply(0x70, 0x17), 6000);
  EXPECT_EQ(decodeReply(0xFF, 0xFF), 0xFFFF);
  EXPECT_EQ(decodeReply(0x00, 0x00), 0);
}

TEST(MaestroProtocol, DescribeErrorsNamesTheBits) {
  EXPECT_EQ(describeErrors(0), "none");
  EXPECT_EQ(describeErrors(kSerialTimeoutError), "serial_timeout");
  EXPECT_EQ(describeErrors(kSerialSignalError | kSerialProtocolError), "serial_signal, serial_protocol");
  EXPECT_EQ(describeErrors(1u << 12), "bit12");
}

TEST(MaestroProtocol, SpeedForRateNeverExceedsTheRatedSpeed) {
  // 6 rad/s at 636.6 us/rad = 3819.7 us/s = 152.8 qus per 10 ms -> 152.
  EXPECT_EQ(speedForRate(6.0, 636.62), 152);
  EXPECT_EQ(speedForRate(1e-6, 636.62), 1);  // never 0, which would mean unlimited
  EXPECT_EQ(speedForRate(1e9, 636.62), kMaxDataValue);
}

}  // namespace
}  // namespace maestro
}  // namespace asc_fish
