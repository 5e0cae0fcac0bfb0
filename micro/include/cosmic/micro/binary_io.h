#pragma once
/// @file binary_io.h
/// Little helpers to write and read plain values and vectors of them in native binary form,
/// with a clear error on a short read. Used by checkpoints (same machine, same build).
/// T must be bitwise copyable: PODs, fixed-size Eigen types, and aggregates of them.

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

} // namespace cosmic::micro::binary
