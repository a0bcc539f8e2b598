#pragma once
// Byte encoding of the Pololu Maestro compact serial protocol (Maestro user's guide, "Serial Servo
// Commands"). Pure functions, so every byte the driver writes is tested without a serial port.
//
// Command bytes have the top bit set; data bytes carry 7 bits each. Targets and positions are in
// quarter-microseconds of pulse width; a 14-bit value v travels as (v & 0x7F, (v >> 7) & 0x7F).
// Replies (Get Position, Get Errors) are two bytes, low byte first, full 8 bits each.
#include <cstdint>
#include <string>
#include <vector>

namespace asc_fish {
namespace maestro {

using Bytes = std::vector<std::uint8_t>;

constexpr std::uint8_t kSetTarget = 0x84;
constexpr std::uint8_t kSetSpeed = 0x87;
constexpr std::uint8_t kSetAcceleration = 0x89;
constexpr std::uint8_t kGetPosition = 0x90;
constexpr std::uint8_t kGetErrors = 0xA1;
constexpr std::uint8_t kGoHome = 0xA2;

constexpr int kMaxChannel = 23;               // the 24-channel Mini Maestro; smaller boards have fewer
constexpr std::uint16_t kMaxDataValue = 0x3FFF;  // 14 bits
constexpr int kReplyBytes = 2;

// Error register bits (Get Errors clears the register on the board as it answers).
enum ErrorBit : std::uint16_t {
  kSerialSignalError = 1u << 0,
  kSerialOverrunError = 1u << 1,
  kSerialBufferFull = 1u << 2,
  kSerialCrcError = 1u << 3,
  kSerialProtocolError = 1u << 4,
  kSerialTimeoutError = 1u << 5,
  kScriptStackError = 1u << 6,
  kScriptCallStackError = 1u << 7,
  kScriptProgramCounterError = 1u << 8,
};
// "serial_timeout, serial_protocol" style list of the bits set; "none" for 0.
std::string describeErrors(std::uint16_t errors);

// Each throws std::invalid_argument for a channel above kMaxChannel or a value above kMaxDataValue.
// target: quarter-microseconds (0 tells the board to stop sending pulses on that channel).
Bytes setTarget(int channel, std::uint16_t target_qus);
// speed: units of 0.25 us per 10 ms (0 = unlimited); acceleration: 0.25 us / 10 ms / 80 ms, 0..255.
Bytes setSpeed(int channel, std::uint16_t speed);
Bytes setAcceleration(int channel, std::uint16_t acceleration);
Bytes getPosition(int channel);  // reply: 2 bytes, the position in quarter-microseconds
Bytes getErrors();               // reply: 2 bytes, the error register
Bytes goHome();

// The two reply bytes of Get Position / Get Errors, low byte first.
std::uint16_t decodeReply(std::uint8_t low, std::uint8_t high);

// Set Speed value for a joint's rated speed: rad/s * us/rad in 0.25 us per 10 ms, rounded down so
// the board never allows more than the rated speed (at least 1: 0 would mean unlimited).
std::uint16_t speedForRate(double rad_per_s, double us_per_rad);

}  // namespace maestro
}  // namespace asc_fish
