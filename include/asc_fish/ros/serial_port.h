#pragma once
// SerialPort: a blocking-with-timeout serial port on Boost.Asio. Every call returns false with a
// message instead of throwing, and no call can hang: reads and writes give up after their timeout,
// which is what a servo driver needs when the USB cable is pulled mid-command.
#include <boost/asio/io_context.hpp>
#include <boost/asio/serial_port.hpp>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace asc_fish {

class SerialPort {
 public:
  SerialPort();
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  // Opens `path` raw, 8N1, no flow control, at `baud`; drops any bytes already waiting.
  bool open(const std::string& path, unsigned baud, std::string* error);
  void close();
  bool isOpen() const { return port_.is_open(); }

  bool write(const std::vector<std::uint8_t>& bytes, std::chrono::milliseconds timeout,
             std::string* error);
  // Reads exactly n bytes, or fails after `timeout`.
  bool read(std::size_t n, std::chrono::milliseconds timeout, std::vector<std::uint8_t>* out,
            std::string* error);

 private:
  // Runs the pending asynchronous operation for at most `timeout`; cancels it if it is not done.
  bool runFor(std::chrono::milliseconds timeout, const char* what, std::string* error);

  boost::asio::io_context io_;
  boost::asio::serial_port port_;
  boost::system::error_code result_;
  bool done_ = false;
};

}  // namespace asc_fish
