// A checked file (magic, version, size, CRC-32) round-trips its payload, and every corruption
// of it is refused: each single-byte flip, a truncation, another format version.
#include "common/temp_dir.h"

#include <cosmic/micro/checked_file.h>
#include <fstream>
#include <gtest/gtest.h>
#include <iterator>
#include <stdexcept>
#include <string>

using namespace cosmic::micro;

namespace {
constexpr char magic[9] = "COSMTEST";

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void put_bytes(const std::string& path, const std::string& b) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << b;
}

/// The message of read_checked_file's refusal, or "" if it accepted the file.
std::string refusal(const std::string& path, std::uint32_t version = 3) {
  try {
    read_checked_file(path, magic, version, "test file");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}
} // namespace

TEST(CheckedFile, RoundTripsThePayload) {
  cosmic::test::TempDir dir;
  const std::string path = (dir.path() / "a.bin").string();
  std::string payload;
  for (int i = 0; i < 300; ++i)
    payload.push_back(static_cast<char>(i * 37));
  write_checked_file(path, magic, 3, [&](std::ostream& os) { os << payload; });
  EXPECT_EQ(read_checked_file(path, magic, 3, "test file"), payload);
}

TEST(CheckedFile, EverySingleByteFlipIsRefused) {
  cosmic::test::TempDir dir;
  const std::string path = (dir.path() / "a.bin").string();
  write_checked_file(path, magic, 3, [](std::ostream& os) {
    for (int i = 0; i < 100; ++i)
      os.write(reinterpret_cast<const char*>(&i), sizeof i);
  });
  const std::string good = bytes_of(path);
  for (std::size_t at = 0; at < good.size(); ++at)
    for (const unsigned char mask : {0x01, 0x80, 0xff}) {
      std::string bad = good;
      bad[at] = static_cast<char>(bad[at] ^ mask);
      put_bytes(path, bad);
      EXPECT_NE(refusal(path), "") << "flip of byte " << at << " by " << int(mask) << " accepted";
    }
  put_bytes(path, good);
  EXPECT_EQ(refusal(path), "");
}

TEST(CheckedFile, TruncationVersionAndMagicAreNamed) {
  cosmic::test::TempDir dir;
  const std::string path = (dir.path() / "a.bin").string();
  write_checked_file(path, magic, 3, [](std::ostream& os) { os << "some state"; });
  const std::string good = bytes_of(path);
  EXPECT_NE(refusal(path, 4).find("format version 3"), std::string::npos) << refusal(path, 4);
  put_bytes(path, good.substr(0, good.size() - 1));
  EXPECT_NE(refusal(path).find("does not match the file size"), std::string::npos);
  put_bytes(path, good.substr(0, 10));
  EXPECT_NE(refusal(path).find("truncated"), std::string::npos);
  put_bytes(path, "COSMRUN1" + good.substr(8));
  EXPECT_NE(refusal(path).find("bad magic"), std::string::npos);
  EXPECT_NE(refusal((dir.path() / "none.bin").string()).find("cannot open"), std::string::npos);
}
