#include "common/expect_error.h"
#include "common/synthetic_snapshot.h"
#include "common/temp_dir.h"

#include <chrono>
#include <cosmic/micro/snapshot_io.h>
#include <cstring>
#include <filesystem>
#include <gtest/gtest.h>

using namespace cosmic::micro;
using namespace cosmic::test;

namespace {

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}
bool same_bits(const Vec2& a, const Vec2& b) {
  return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y());
}
template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  if (a.size() != b.size())
    return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (!same_bits(a[k], b[k]))
      return false;
  return true;
}

void expect_bit_identical(const ContactNetworkSnapshot& a, const ContactNetworkSnapshot& b) {
  EXPECT_EQ(a.run_id, b.run_id);
  EXPECT_EQ(a.step, b.step);
  EXPECT_TRUE(same_bits(a.time, b.time));
  for (int w = 0; w < 4; ++w)
    EXPECT_TRUE(same_bits(a.wall_position[w], b.wall_position[w])) << "wall " << w;
  EXPECT_TRUE(same_bits(a.centre, b.centre));
  EXPECT_TRUE(same_bits(a.rotation, b.rotation));
  EXPECT_TRUE(same_bits(a.velocity, b.velocity));
  EXPECT_TRUE(same_bits(a.angular_velocity, b.angular_velocity));
  EXPECT_TRUE(same_bits(a.vertices, b.vertices));
  EXPECT_EQ(a.vertex_offset, b.vertex_offset);
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  for (std::size_t k = 0; k < a.contacts.size(); ++k) {
    const auto &p = a.contacts[k], &q = b.contacts[k];
    EXPECT_EQ(p.i, q.i);
    EXPECT_EQ(p.j, q.j);
    EXPECT_TRUE(same_bits(p.point, q.point) && same_bits(p.normal, q.normal) &&
                same_bits(p.force, q.force) && same_bits(p.overlap_area, q.overlap_area))
        << "contact " << k;
  }
}

/// Rewrites the checksum of a file image after a deliberate edit.
void fix_checksum(std::string& image) {
  const std::uint32_t crc = crc32_ieee(image.data(), image.size() - 4);
  std::memcpy(&image[image.size() - 4], &crc, 4);
}

/// Offset of the vertex_offset array in a file image of `s`.
std::size_t vertex_offset_position(const ContactNetworkSnapshot& s) {
  return snapshot_header_bytes +
         8 * (6 * s.grain_count() + 2 * s.vertices.size() + 7 * s.contacts.size());
}

class SnapshotFile : public ::testing::Test {
protected:
  void SetUp() override {
    snap = small_snapshot();
    path = dir.file("snap.bin");
    write_snapshot(path, snap);
    image = read_all(path);
  }
  void rewrite(const std::string& bytes) { write_all(path, bytes); }

  TempDir dir;
  ContactNetworkSnapshot snap;
  std::string path;
  std::string image;
};

} // namespace

TEST(Crc32, KnownValuesAndContinuation) {
  EXPECT_EQ(crc32_ieee("123456789", 9), 0xCBF43926u);
  EXPECT_EQ(crc32_ieee("", 0), 0u);
  const std::string text = "The quick brown fox jumps over the lazy dog";
  EXPECT_EQ(crc32_ieee(text.data(), text.size()), 0x414FA339u);
  for (std::size_t cut = 0; cut <= text.size(); ++cut)
    EXPECT_EQ(crc32_ieee(text.data() + cut, text.size() - cut, crc32_ieee(text.data(), cut)),
              0x414FA339u);
}

TEST_F(SnapshotFile, RoundTripIsBitExact) {
  EXPECT_EQ(image.size(), 96 + 8 * (6 * 3 + 2 * 12 + 7 * 4) + 4 * (3 + 1 + 8) + 0 + 12);
  const auto back = read_snapshot(path);
  expect_bit_identical(snap, back);
  EXPECT_TRUE(back.contacts[2].is_wall());
  EXPECT_EQ(back.contacts[3].wall(), 2);
  EXPECT_EQ(encode_snapshot(back), image); // re-encoding gives the same bytes
  EXPECT_EQ(dir.entry_count(), 1u);        // no temporary left behind
}

TEST_F(SnapshotFile, MatchingRunIdIsAccepted) {
  EXPECT_NO_THROW(read_snapshot(path, snap.run_id));
}

TEST(SnapshotIo, EmptyAndOddSizedSnapshotsRoundTrip) {
  TempDir dir;
  ContactNetworkSnapshot empty; // default-constructed: even vertex_offset is empty
  write_snapshot(dir.file("empty.bin"), empty);
  empty.vertex_offset = {0};
  expect_bit_identical(empty, read_snapshot(dir.file("empty.bin")));
  auto two = small_snapshot(); // N + 1 + 2C odd: exercises the padding
  two.contacts.pop_back();
  ASSERT_EQ((two.grain_count() + 1 + 2 * two.contacts.size()) % 2, 0u);
  two.contacts.clear();
  two.centre.pop_back();
  two.rotation.pop_back();
  two.velocity.pop_back();
  two.angular_velocity.pop_back();
  two.vertex_offset.pop_back();
  two.vertices.resize(two.vertex_offset.back());
  ASSERT_EQ((two.grain_count() + 1 + 2 * two.contacts.size()) % 2, 1u);
  write_snapshot(dir.file("two.bin"), two);
  expect_bit_identical(two, read_snapshot(dir.file("two.bin")));
}

TEST_F(SnapshotFile, MissingFileIsReported) {
  expect_runtime_error([&] { read_snapshot(path + ".missing"); },
                       {path + ".missing", "cannot open", "No such file"});
}

TEST_F(SnapshotFile, BadMagicIsRefused) {
  image[3] = 'X';
  rewrite(image);
  expect_runtime_error([&] { read_snapshot(path); }, {path, "not a cosmic", "bad magic"});
  rewrite("hello");
  expect_runtime_error([&] { read_snapshot(path); }, {path, "bad magic"});
}

TEST_F(SnapshotFile, OtherVersionIsRefused) {
  const std::uint32_t v = 7;
  std::memcpy(&image[8], &v, 4);
  rewrite(image);
  expect_runtime_error([&] { read_snapshot(path); }, {path, "format version 7", "reads version 1"});
}

TEST_F(SnapshotFile, TruncatedFileIsRefused) {
  rewrite(image.substr(0, image.size() - 100));
  expect_runtime_error([&] { read_snapshot(path); },
                       {path, "truncated", "expected " + std::to_string(image.size()) + " bytes",
                        "has " + std::to_string(image.size() - 100) + " bytes"});
  rewrite(image.substr(0, 50)); // inside the header
  expect_runtime_error([&] { read_snapshot(path); }, {path, "truncated", "has 50 bytes"});
}

TEST_F(SnapshotFile, TrailingDataIsRefused) {
  rewrite(image + "xyz");
  expect_runtime_error([&] { read_snapshot(path); }, {path, "size mismatch", "trailing"});
}

TEST_F(SnapshotFile, FlippedByteIsDetectedByTheChecksum) {
  for (std::size_t pos : {std::size_t{20}, std::size_t{200}, image.size() - 20}) {
    auto bad = image;
    bad[pos] ^= 0x10;
    rewrite(bad);
    expect_runtime_error([&] { read_snapshot(path); }, {path, "checksum mismatch", "corrupt"});
  }
  auto bad = image;
  bad[image.size() - 8] = 'x'; // the end marker
  rewrite(bad);
  expect_runtime_error([&] { read_snapshot(path); }, {path, "end marker"});
}

TEST_F(SnapshotFile, WrongRunIdIsRefused) {
  expect_runtime_error(
      [&] { read_snapshot(path, 0xFFull); },
      {path, "belongs to run 0x0123456789abcdef", "expected run 0x00000000000000ff"});
}

TEST_F(SnapshotFile, NonMonotoneVertexOffsetIsRefused) {
  const std::int32_t bad_offset = 2; // grain 1 would end before it starts (4)
  std::memcpy(&image[vertex_offset_position(snap) + 8], &bad_offset, 4);
  fix_checksum(image);
  rewrite(image);
  expect_runtime_error([&] { read_snapshot(path); },
                       {path, "counts inconsistent", "not monotone at grain 1"});
}

TEST_F(SnapshotFile, LastVertexOffsetMustBeVertexCount) {
  const std::int32_t bad_offset = 11;
  std::memcpy(&image[vertex_offset_position(snap) + 12], &bad_offset, 4);
  fix_checksum(image);
  rewrite(image);
  expect_runtime_error([&] { read_snapshot(path); },
                       {path, "last vertex_offset is 11", "12 vertices"});
}

TEST_F(SnapshotFile, ContactIdOutOfRangeIsRefused) {
  const std::size_t j_array =
      vertex_offset_position(snap) + 4 * (snap.grain_count() + 1) + 4 * snap.contacts.size();
  for (std::int32_t bad_j : {3, -5, 0}) { // beyond N, no such wall, i == j (contact 0 has i 0)
    auto bad = image;
    std::memcpy(&bad[j_array], &bad_j, 4);
    fix_checksum(bad);
    rewrite(bad);
    expect_runtime_error([&] { read_snapshot(path); },
                         {path, "contact 0 has grain ids (0, " + std::to_string(bad_j) + ")"});
  }
}

TEST(SnapshotIo, InconsistentSnapshotIsNotWritten) {
  TempDir dir;
  auto s = small_snapshot();
  s.rotation.pop_back();
  expect_runtime_error([&] { write_snapshot(dir.file("x.bin"), s); },
                       {dir.file("x.bin"), "rotation has 2 entries, expected 3"});
  s = small_snapshot();
  s.contacts[1].i = 17;
  expect_runtime_error([&] { write_snapshot(dir.file("x.bin"), s); }, {"contact 1"});
  EXPECT_EQ(dir.entry_count(), 0u);
}

TEST(SnapshotIo, BiaxialSizedSnapshotRoundTripsQuickly) {
  TempDir dir;
  const auto s = grid_snapshot(35, 72); // 2520 grains, about 7800 contacts
  const std::string path = dir.file("big.bin");
  const auto t0 = std::chrono::steady_clock::now();
  write_snapshot(path, s);
  const auto t1 = std::chrono::steady_clock::now();
  const auto back = read_snapshot(path, s.run_id);
  const auto t2 = std::chrono::steady_clock::now();
  const auto image = encode_snapshot(s);
  const auto t3 = std::chrono::steady_clock::now();
  expect_bit_identical(s, back);
  const double write_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  const double read_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
  std::cout << "snapshot of " << s.grain_count() << " grains, " << s.contacts.size()
            << " contacts, " << std::filesystem::file_size(path) << " bytes: write " << write_ms
            << " ms (incl. fsync), read " << read_ms << " ms, encoding alone "
            << std::chrono::duration<double, std::milli>(t3 - t2).count() << " ms\n";
  EXPECT_LT(write_ms, 2000.0); // a loose guard against pathologies, not a benchmark
}

TEST_F(SnapshotFile, HeaderAloneIsReadAndChecked) {
  const auto h = read_snapshot_header(path, snap.run_id);
  EXPECT_EQ(h.format_version, 1u);
  EXPECT_EQ(h.run_id, snap.run_id);
  EXPECT_EQ(h.step, snap.step);
  EXPECT_EQ(h.time, snap.time);
  EXPECT_EQ(h.grain_count, 3u);
  EXPECT_EQ(h.vertex_count, 12u);
  EXPECT_EQ(h.contact_count, 4u);
  EXPECT_EQ(h.wall_position[1], 3.0);
  EXPECT_EQ(h.file_bytes, image.size());
  expect_runtime_error([&] { read_snapshot_header(path, 1); }, {path, "belongs to run"});
  rewrite(image.substr(0, image.size() - 1));
  expect_runtime_error([&] { read_snapshot_header(path); }, {path, "truncated"});
  rewrite(image.substr(0, 40));
  expect_runtime_error([&] { read_snapshot_header(path); }, {path, "truncated", "has 40 bytes"});
  rewrite("");
  expect_runtime_error([&] { read_snapshot_header(path); }, {path, "bad magic"});
}

TEST_F(SnapshotFile, CorruptCountsInTheHeaderAreRefused) {
  auto bad = image;
  const std::uint64_t huge = 1ull << 40;
  std::memcpy(&bad[40], &huge, 8); // grain count
  rewrite(bad);
  expect_runtime_error([&] { read_snapshot(path); },
                       {path, "counts inconsistent", "header says 1099511627776 grains"});
  bad = image;
  const std::uint64_t one_more = snap.contacts.size() + 1;
  std::memcpy(&bad[56], &one_more, 8); // contact count
  rewrite(bad);
  expect_runtime_error([&] { read_snapshot(path); }, {path, "truncated", "5 contacts"});
}
