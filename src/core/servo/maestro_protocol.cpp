#include "asc_fish/core/servo/maestro_protocol.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace asc_fish {
namespace maestro {

namespace {
std::uint8_t checkedChannel(int channel) {
  if (channel < 0 || channel > kMaxChannel) {
    throw std::invalid_argument("maestro: channel must be 0.." + std::to_string(kMaxChannel) +
                                ", got " + std::to_string(channel));
  }
  return static_cast<std::uint8_t>(channel);
}

Bytes channelValue(std::uint8_t command, int channel, std::uint16_t value) {
  if (value > kMaxDataValue) {
    throw std::invalid_argument("maestro: value must be 0.." + std::to_string(kMaxDataValue) +
                                ", got " + std::to_string(value));
  }
  return {command, checkedChannel(channel), static_cast<std::uint8_t>(value & 0x7F),
          static_cast<std::uint8_t>((value >> 7) & 0x7F)};
}
}  // namespace

std::string describeErrors(std::uint16_t errors) {
  static const char* const names[] = {"serial_signal",  "serial_overrun",    "serial_buffer_full",
                                      "serial_crc",     "serial_protocol",   "serial_timeout",
                                      "script_stack",   "script_call_stack", "script_program_counter"};
  std::string out;
  for (int bit = 0; bit < 16; ++bit) {
    if (!(errors & (1u << bit))) continue;
    if (!out.empty()) out += ", ";
    out += bit < 9 ? names[bit] : "bit" + std::to_string(bit);
  }
  return out.empty() ? "none" : out;
}

Bytes setTarget(int channel, std::uint16_t target_qus) {
  return channelValue(kSetTarget, channel, target_qus);
}
Bytes setSpeed(int channel, std::uint16_t speed) { return channelValue(kSetSpeed, channel, speed); }
Bytes setAcceleration(int channel, std::uint16_t acceleration) {
  if (acceleration > 255) {
    throw std::invalid_argument("maestro: acceleration must be 0..255, got " +
                                std::to_string(acceleration));
  }
  return channelValue(kSetAcceleration, channel, acceleration);
}
Bytes getPosition(int channel) { return {kGetPosition, checkedChannel(channel)}; }
Bytes getErrors() { return {kGetErrors}; }
Bytes goHome() { return {kGoHome}; }

std::uint16_t decodeReply(std::uint8_t low, std::uint8_t high) {
  return static_cast<std::uint16_t>(low | (high << 8));
}

std::uint16_t speedForRate(double rad_per_s, double us_per_rad) {
  const double units = rad_per_s * std::abs(us_per_rad) * 4.0 * 0.01;  // qus per 10 ms
  if (!std::isfinite(units)) return 1;
  return static_cast<std::uint16_t>(std::clamp(std::floor(units), 1.0, double{kMaxDataValue}));
}

}  // namespace maestro
}  // namespace asc_fish
