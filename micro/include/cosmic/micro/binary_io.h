#pragma once
/// @file binary_io.h
/// Little helpers to write and read plain values and vectors of them in native binary form,
/// with a clear error on a short read. Used by checkpoints (same machine, same build).
/// T must be bitwise copyable: PODs, fixed-size Eigen types, and aggregates of them.

#include <cstdint>
#include <cstring>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace cosmic::micro::binary {

template <typename T>
void put(std::ostream& os, const T& v) {
  os.write(reinterpret_cast<const char*>(&v), sizeof(T));
}

template <typename T>
void put(std::ostream& os, const std::vector<T>& v) {
  const std::uint64_t n = v.size();
  put(os, n);
  os.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
}

template <typename T>
void get(std::istream& is, T& v, const char* what) {
  if (!is.read(reinterpret_cast<char*>(&v), sizeof(T)))
    throw std::runtime_error(std::string("truncated data while reading ") + what);
}

template <typename T>
void get(std::istream& is, std::vector<T>& v, const char* what) {
  std::uint64_t n = 0;
  get(is, n, what);
  if (n > (std::uint64_t(1) << 34))
    throw std::runtime_error(std::string("implausible array size while reading ") + what);
  v.resize(n);
  if (!is.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T))))
    throw std::runtime_error(std::string("truncated data while reading ") + what);
}

/// Writes an 8-character magic and a format version.
inline void put_header(std::ostream& os, const char (&magic)[9], std::uint32_t version) {
  os.write(magic, 8);
  put(os, version);
}

/// Reads what put_header wrote, accepting the versions [oldest, newest]; returns the version.
/// `what` names the kind of file in the messages.
inline std::uint32_t read_header(std::istream& is, const char (&magic)[9], std::uint32_t oldest,
                                 std::uint32_t newest, const std::string& what) {
  char m[8];
  if (!is.read(m, 8) || std::memcmp(m, magic, 8) != 0)
    throw std::runtime_error("not a " + what + " (bad magic)");
  std::uint32_t v = 0;
  get(is, v, "format version");
  if (v < oldest || v > newest)
    throw std::runtime_error(
        what + " has format version " + std::to_string(v) + ", this build reads version " +
        (oldest == newest ? std::to_string(newest)
                          : std::to_string(oldest) + " to " + std::to_string(newest)));
  return v;
}

/// Reads and checks what put_header wrote (exactly `version`).
inline void check_header(std::istream& is, const char (&magic)[9], std::uint32_t version,
                         const std::string& what) {
  read_header(is, magic, version, version, what);
}

} // namespace cosmic::micro::binary
