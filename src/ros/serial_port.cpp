#include "asc_fish/ros/serial_port.h"

#include <termios.h>

#include <boost/asio/read.hpp>
#include <boost/asio/write.hpp>

namespace asc_fish {

namespace asio = boost::asio;

SerialPort::SerialPort() : port_(io_) {}

SerialPort::~SerialPort() { close(); }

bool SerialPort::open(const std::string& path, unsigned baud, std::string* error) {
  close();
  boost::system::error_code ec;
  port_.open(path, ec);
  if (ec) {
    *error = "cannot open " + path + ": " + ec.message();
    return false;
  }
  // Asio puts the port in raw mode on open; these make the line settings explicit.
  using sp = asio::serial_port_base;
  port_.set_option(sp::baud_rate(baud), ec);
  if (!ec) port_.set_option(sp::character_size(8), ec);
  if (!ec) port_.set_option(sp::parity(sp::parity::none), ec);
  if (!ec) port_.set_option(sp::stop_bits(sp::stop_bits::one), ec);
  if (!ec) port_.set_option(sp::flow_control(sp::flow_control::none), ec);
  if (ec) {
    *error = "cannot configure " + path + ": " + ec.message();
    close();
    return false;
  }
  // Stale bytes from before (a half reply) would shift every later reply.
  ::tcflush(port_.native_handle(), TCIOFLUSH);
  return true;
}

void SerialPort::close() {
  if (!port_.is_open()) return;
  boost::system::error_code ec;
  port_.cancel(ec);
  port_.close(ec);
}

bool SerialPort::runFor(std::chrono::milliseconds timeout, const char* what, std::string* error) {
  io_.restart();
  io_.run_for(timeout);
  if (!done_) {
    boost::system::error_code ec;
    port_.cancel(ec);
    io_.restart();
    io_.run();  // lets the cancelled handler run
    *error = std::string(what) + " timed out after " + std::to_string(timeout.count()) + " ms";
    return false;
  }
  if (result_) {
    *error = std::string(what) + " failed: " + result_.message();
    return false;
  }
  return true;
}

bool SerialPort::write(const std::vector<std::uint8_t>& bytes, std::chrono::milliseconds timeout,
                       std::string* error) {
  if (!port_.is_open()) {
    *error = "write: port not open";
    return false;
  }
  done_ = false;
  asio::async_write(port_, asio::buffer(bytes), [this](const boost::system::error_code& ec, std::size_t) {
    result_ = ec;
    done_ = true;
  });
  return runFor(timeout, "write", error);
}

bool SerialPort::read(std::size_t n, std::chrono::milliseconds timeout, std::vector<std::uint8_t>* out,
                      std::string* error) {
  if (!port_.is_open()) {
    *error = "read: port not open";
    return false;
  }
  out->assign(n, 0);
  done_ = false;
  asio::async_read(port_, asio::buffer(*out), [this](const boost::system::error_code& ec, std::size_t) {
    result_ = ec;
    done_ = true;
  });
  return runFor(timeout, "read", error);
}

}  // namespace asc_fish
