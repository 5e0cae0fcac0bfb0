#include "cosmic/micro/checked_file.h"

#include "cosmic/micro/atomic_file.h"
#include "cosmic/micro/binary_io.h"
#include "cosmic/micro/crc32.h"

#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

namespace cosmic::micro {

void write_checked_file(const std::string& path, const char (&magic)[9], std::uint32_t version,
                        const std::function<void(std::ostream&)>& body) {
  std::ostringstream payload(std::ios::binary);
  body(payload);
  if (!payload)
    throw std::runtime_error("cannot serialise the payload of '" + path + "'");
  const std::string bytes = payload.str();
  write_file_atomically(path, [&](std::ostream& os) {
    binary::put_header(os, magic, version);
    binary::put(os, static_cast<std::uint64_t>(bytes.size()));
    os.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    binary::put(os, crc32_ieee(bytes.data(), bytes.size()));
  });
}

std::string read_checked_file(const std::string& path, const char (&magic)[9],
                              std::uint32_t version, const std::string& what) {
  std::ifstream is(path, std::ios::binary);
  if (!is)
    throw std::runtime_error("cannot open " + what + " '" + path + "'");
  const std::string file((std::istreambuf_iterator<char>(is)), std::istreambuf_iterator<char>());
  const auto refuse = [&](const std::string& why) {
    return std::runtime_error(what + " '" + path + "' is refused: " + why);
  };
  constexpr std::size_t head = 8 + sizeof(std::uint32_t) + sizeof(std::uint64_t);
  if (file.size() < head + sizeof(std::uint32_t))
    throw refuse("truncated (" + std::to_string(file.size()) + " bytes)");
  if (std::memcmp(file.data(), magic, 8) != 0)
    throw refuse("not a " + what + " (bad magic)");
  std::uint32_t v = 0;
  std::uint64_t size = 0;
  std::memcpy(&v, file.data() + 8, sizeof v);
  std::memcpy(&size, file.data() + 12, sizeof size);
  if (v != version)
    throw refuse("format version " + std::to_string(v) + ", this build reads version " +
                 std::to_string(version));
  if (size != file.size() - head - sizeof(std::uint32_t))
    throw refuse("payload size " + std::to_string(size) + " does not match the file size " +
                 std::to_string(file.size()));
  std::uint32_t stored = 0;
  std::memcpy(&stored, file.data() + head + size, sizeof stored);
  const std::uint32_t computed = crc32_ieee(file.data() + head, size);
  if (stored != computed)
    throw refuse("checksum mismatch (the file is corrupt)");
  return file.substr(head, size);
}

} // namespace cosmic::micro
