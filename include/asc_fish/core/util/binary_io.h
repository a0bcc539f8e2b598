#pragma once
// Little-endian binary files with a trailing FNV-1a checksum: what the policy file and the
// learner checkpoint are written in. A reader that runs past the end, finds bytes after the
// checksum or a checksum that does not match throws std::runtime_error naming the file (its
// `label`, e.g. "policy file /tmp/p.bin") and what it was reading.
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace asc_fish {

std::uint64_t fnv1a(const std::string& bytes);

class BinaryWriter {
 public:
  template <typename T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out_.append(b, sizeof(T));
  }
  void putBytes(const std::string& s) { out_ += s; }
  // uint64 length, then the bytes.
  void putString(const std::string& s);
  // uint64 count, then the values.
  template <typename T>
  void putArray(const T* values, std::uint64_t n) {
    put(n);
    out_.append(reinterpret_cast<const char*>(values), n * sizeof(T));
  }
  const std::string& bytes() const { return out_; }
  // The bytes with their checksum appended.
  std::string finish() const;

 private:
  std::string out_;
};

class BinaryReader {
 public:
  BinaryReader(std::string bytes, std::string label) : bytes_(std::move(bytes)), label_(std::move(label)) {}
  // Reads the whole file; throws when it cannot be opened.
  static BinaryReader fromFile(const std::string& path, const std::string& label);

  template <typename T>
  T get(const char* what) {
    need(sizeof(T), what);
    T v;
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::string bytes(std::size_t n, const char* what);
  std::string getString(const char* what);
  // An array written by putArray; `expected` (when >= 0) is the count it must hold.
  template <typename T>
  std::vector<T> getArray(const char* what, long long expected = -1) {
    const auto n = get<std::uint64_t>(what);
    if (expected >= 0 && n != static_cast<std::uint64_t>(expected)) wrongCount(what, n, expected);
    if (n > remaining() / sizeof(T)) truncated(what);
    std::vector<T> v(n);
    // An empty vector's data() may be null, and memcpy from or to null is undefined even for 0
    // bytes (UBSan's finding on a policy file's empty prior array).
    if (n > 0) std::memcpy(v.data(), bytes_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return v;
  }
  // Reads the checksum, which must cover everything before it and end the file.
  void verifyChecksum();

  std::size_t pos() const { return pos_; }
  std::size_t remaining() const { return bytes_.size() - pos_; }
  const std::string& label() const { return label_; }
  [[noreturn]] void fail(const std::string& what) const;

 private:
  void need(std::size_t n, const char* what) const {
    if (pos_ + n > bytes_.size()) truncated(what);
  }
  [[noreturn]] void truncated(const char* what) const;
  [[noreturn]] void wrongCount(const char* what, std::uint64_t n, long long expected) const;

  std::string bytes_;
  std::string label_;
  std::size_t pos_ = 0;
};

}  // namespace asc_fish
