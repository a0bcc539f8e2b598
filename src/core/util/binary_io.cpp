#include "asc_fish/core/util/binary_io.h"

#include <fstream>
#include <iterator>
#include <stdexcept>

namespace asc_fish {

std::uint64_t fnv1a(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

void BinaryWriter::putString(const std::string& s) {
  put(static_cast<std::uint64_t>(s.size()));
  out_ += s;
}

std::string BinaryWriter::finish() const {
  BinaryWriter w;
  w.out_ = out_;
  w.put(fnv1a(out_));
  return w.out_;
}

BinaryReader BinaryReader::fromFile(const std::string& path, const std::string& label) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot open " + label);
  return BinaryReader(std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>()), label);
}

std::string BinaryReader::bytes(std::size_t n, const char* what) {
  need(n, what);
  std::string s = bytes_.substr(pos_, n);
  pos_ += n;
  return s;
}

std::string BinaryReader::getString(const char* what) {
  const auto n = get<std::uint64_t>(what);
  if (n > remaining()) truncated(what);
  return bytes(static_cast<std::size_t>(n), what);
}

void BinaryReader::verifyChecksum() {
  const std::size_t hashed = pos_;
  const auto hash = get<std::uint64_t>("the checksum");
  if (remaining() != 0) fail("has " + std::to_string(remaining()) + " unexpected bytes after the checksum");
  if (hash != fnv1a(bytes_.substr(0, hashed))) fail("is corrupted (checksum mismatch)");
}

void BinaryReader::fail(const std::string& what) const { throw std::runtime_error(label_ + " " + what); }

void BinaryReader::truncated(const char* what) const {
  fail(std::string("is truncated (ends inside ") + what + " at byte " + std::to_string(pos_) + " of " +
       std::to_string(bytes_.size()) + ")");
}

void BinaryReader::wrongCount(const char* what, std::uint64_t n, long long expected) const {
  fail(std::string("holds ") + std::to_string(n) + " values in " + what + "; expected " + std::to_string(expected));
}

}  // namespace asc_fish
