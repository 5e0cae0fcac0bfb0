#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cosmic/micro/atomic_file.h>
#include <cosmic/micro/snapshot_io.h>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace cosmic::micro {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the snapshot layout is little-endian");
static_assert(sizeof(Vec2) == 2 * sizeof(double), "Vec2 arrays are written as raw doubles");
static_assert(sizeof(double) == 8 && sizeof(std::int32_t) == 4);

namespace {

/// Counts above this are refused (ids are int32).
constexpr std::uint64_t max_count = 0x7FFFFFFFull;

std::string hex64(std::uint64_t v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "0x%016" PRIx64, v);
  return buf;
}

std::string hex32(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08" PRIx32, v);
  return buf;
}

/// File size implied by the counts (the counts must not exceed max_count).
std::uint64_t expected_size(std::uint64_t n, std::uint64_t v, std::uint64_t c) {
  const std::uint64_t ints = n + 1 + 2 * c;
  const std::uint64_t padding = (ints % 2) * 4;
  return snapshot_header_bytes + 8 * (6 * n + 2 * v + 7 * c) + 4 * ints + padding +
         snapshot_trailer_bytes;
}

/// Appends raw bytes to a preallocated image.
class Writer {
public:
  explicit Writer(std::string& out) : out_(out) {}
  template <class T>
  void value(const T& v) {
    bytes(&v, sizeof(T));
  }
  void bytes(const void* p, std::size_t n) {
    if (n > 0)
      std::memcpy(&out_[pos_], p, n);
    pos_ += n;
  }
  std::size_t pos() const { return pos_; }

private:
  std::string& out_;
  std::size_t pos_ = 0;
};

/// Reads raw bytes from an image whose size has been checked.
class Reader {
public:
  Reader(std::string_view in, std::size_t pos) : in_(in), pos_(pos) {}
  template <class T>
  T value() {
    T v;
    bytes(&v, sizeof(T));
    return v;
  }
  void bytes(void* p, std::size_t n) {
    if (n > 0)
      std::memcpy(p, in_.data() + pos_, n);
    pos_ += n;
  }
  template <class T>
  void array(std::vector<T>& v, std::size_t count) {
    v.resize(count);
    bytes(v.data(), count * sizeof(T));
  }
  std::size_t pos() const { return pos_; }

private:
  std::string_view in_;
  std::size_t pos_;
};

[[noreturn]] void refuse(const std::string& name, const std::string& what) {
  throw std::runtime_error("cannot read snapshot '" + name + "': " + what);
}

} // namespace

std::string snapshot_consistency_error(const ContactNetworkSnapshot& s) {
  const std::size_t n = s.grain_count();
  std::ostringstream err;
  auto size_error = [&](const char* field, std::size_t size, std::size_t expected) {
    err << field << " has " << size << " entries, expected " << expected;
    return err.str();
  };
  if (n > max_count || s.vertices.size() > max_count || s.contacts.size() > max_count)
    return "counts inconsistent: more than 2^31-1 grains, vertices or contacts";
  if (s.rotation.size() != n)
    return size_error("rotation", s.rotation.size(), n);
  if (s.velocity.size() != n)
    return size_error("velocity", s.velocity.size(), n);
  if (s.angular_velocity.size() != n)
    return size_error("angular_velocity", s.angular_velocity.size(), n);
  if (n == 0 && s.vertex_offset.empty() && s.vertices.empty())
    return {}; // a default-constructed, empty snapshot
  if (s.vertex_offset.size() != n + 1)
    return size_error("vertex_offset", s.vertex_offset.size(), n + 1);
  if (s.vertex_offset[0] != 0) {
    err << "counts inconsistent: vertex_offset[0] is " << s.vertex_offset[0] << ", expected 0";
    return err.str();
  }
  for (std::size_t g = 0; g < n; ++g)
    if (s.vertex_offset[g + 1] < s.vertex_offset[g]) {
      err << "counts inconsistent: vertex_offset not monotone at grain " << g << " ("
          << s.vertex_offset[g] << " then " << s.vertex_offset[g + 1] << ")";
      return err.str();
    }
  if (static_cast<std::size_t>(s.vertex_offset[n]) != s.vertices.size()) {
    err << "counts inconsistent: last vertex_offset is " << s.vertex_offset[n] << " but there are "
        << s.vertices.size() << " vertices";
    return err.str();
  }
  const auto ni = static_cast<std::int64_t>(n);
  for (std::size_t k = 0; k < s.contacts.size(); ++k) {
    const auto& c = s.contacts[k];
    const bool i_ok = c.i >= 0 && c.i < ni;
    const bool j_ok = (c.j >= 0 && c.j < ni && c.j != c.i) || (c.j < 0 && c.j >= -4);
    if (!i_ok || !j_ok) {
      err << "counts inconsistent: contact " << k << " has grain ids (" << c.i << ", " << c.j
          << ") out of range for " << n << " grains (j may be -1..-4 for a wall)";
      return err.str();
    }
  }
  return {};
}

std::string encode_snapshot(const ContactNetworkSnapshot& s) {
  if (const auto err = snapshot_consistency_error(s); !err.empty())
    throw std::runtime_error("snapshot of step " + std::to_string(s.step) + ": " + err);
  const std::uint64_t n = s.grain_count(), v = s.vertices.size(), c = s.contacts.size();
  std::string out(expected_size(n, v, c), '\0');
  Writer w(out);
  w.bytes(snapshot_magic, 8);
  w.value(snapshot_format_version);
  w.value(std::uint32_t{0});
  w.value(s.run_id);
  w.value(s.step);
  w.value(s.time);
  w.value(n);
  w.value(v);
  w.value(c);
  w.bytes(s.wall_position, sizeof s.wall_position);
  w.bytes(s.centre.data(), n * sizeof(Vec2));
  w.bytes(s.rotation.data(), n * sizeof(double));
  w.bytes(s.velocity.data(), n * sizeof(Vec2));
  w.bytes(s.angular_velocity.data(), n * sizeof(double));
  w.bytes(s.vertices.data(), v * sizeof(Vec2));
  for (const auto& k : s.contacts)
    w.bytes(k.point.data(), sizeof(Vec2));
  for (const auto& k : s.contacts)
    w.bytes(k.normal.data(), sizeof(Vec2));
  for (const auto& k : s.contacts)
    w.bytes(k.force.data(), sizeof(Vec2));
  for (const auto& k : s.contacts)
    w.value(k.overlap_area);
  if (s.vertex_offset.empty())
    w.value(std::int32_t{0}); // empty snapshot without offsets
  else
    w.bytes(s.vertex_offset.data(), (n + 1) * sizeof(std::int32_t));
  for (const auto& k : s.contacts)
    w.value(k.i);
  for (const auto& k : s.contacts)
    w.value(k.j);
  if ((n + 1 + 2 * c) % 2 != 0)
    w.value(std::uint32_t{0});
  w.bytes(snapshot_end_marker, 8);
  w.value(crc32_ieee(out.data(), w.pos()));
  return out;
}

void write_snapshot(const std::string& path, const ContactNetworkSnapshot& s) {
  std::string image;
  try {
    image = encode_snapshot(s);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("cannot write snapshot '" + path + "': " + e.what());
  }
  write_file_atomically(path, image);
}

namespace {

/// Checks magic, version and counts of the first bytes of a file (at least the header if the
/// file is that long); `size` is the whole file's size.
SnapshotHeader decode_header(std::string_view bytes, std::uint64_t size, const std::string& name) {
  if (bytes.size() < 8 || std::memcmp(bytes.data(), snapshot_magic, 8) != 0)
    refuse(name, "not a cosmic contact-network snapshot (bad magic, expected \"COSMICSN\")");
  if (bytes.size() < snapshot_header_bytes)
    refuse(name, "truncated: expected at least " + std::to_string(snapshot_header_bytes) +
                     " bytes of header, file has " + std::to_string(size) + " bytes");
  Reader r(bytes, 8);
  SnapshotHeader h;
  h.format_version = r.value<std::uint32_t>();
  if (h.format_version != snapshot_format_version)
    refuse(name, "snapshot format version " + std::to_string(h.format_version) +
                     ", this build reads version " + std::to_string(snapshot_format_version));
  r.value<std::uint32_t>(); // reserved
  h.run_id = r.value<std::uint64_t>();
  h.step = r.value<std::int64_t>();
  h.time = r.value<double>();
  const auto n = h.grain_count = r.value<std::uint64_t>();
  const auto v = h.vertex_count = r.value<std::uint64_t>();
  const auto c = h.contact_count = r.value<std::uint64_t>();
  r.bytes(h.wall_position, sizeof h.wall_position);
  if (n > max_count || v > max_count || c > max_count)
    refuse(name, "counts inconsistent: header says " + std::to_string(n) + " grains, " +
                     std::to_string(v) + " vertices, " + std::to_string(c) +
                     " contacts (corrupt header?)");
  h.file_bytes = expected_size(n, v, c);
  if (size != h.file_bytes)
    refuse(name, std::string(size < h.file_bytes ? "truncated" : "size mismatch (trailing data)") +
                     ": expected " + std::to_string(h.file_bytes) + " bytes for " +
                     std::to_string(n) + " grains, " + std::to_string(v) + " vertices, " +
                     std::to_string(c) + " contacts, file has " + std::to_string(size) + " bytes");
  return h;
}

void check_run_id(const SnapshotHeader& h, std::optional<std::uint64_t> expected_run_id,
                  const std::string& name) {
  if (expected_run_id && *expected_run_id != h.run_id)
    refuse(name, "snapshot belongs to run " + hex64(h.run_id) + ", expected run " +
                     hex64(*expected_run_id));
}

/// Opens `path` for binary reading and returns its size; refuses (naming it) if it cannot.
std::streamoff open_for_reading(const std::string& path, std::ifstream& in) {
  in.open(path, std::ios::binary);
  if (!in)
    refuse(path, std::string("cannot open: ") + std::strerror(errno));
  in.seekg(0, std::ios::end);
  const auto size = static_cast<std::streamoff>(in.tellg());
  in.seekg(0, std::ios::beg);
  return size;
}

} // namespace

SnapshotHeader read_snapshot_header(const std::string& path,
                                    std::optional<std::uint64_t> expected_run_id) {
  std::ifstream in;
  const std::streamoff size = open_for_reading(path, in);
  std::string head(static_cast<std::size_t>(std::min<std::streamoff>(
                       std::max<std::streamoff>(size, 0), snapshot_header_bytes)),
                   '\0');
  if (size < 0 || !in.read(head.data(), static_cast<std::streamsize>(head.size())))
    refuse(path, std::string("read error: ") + std::strerror(errno));
  const auto h = decode_header(head, static_cast<std::uint64_t>(size), path);
  check_run_id(h, expected_run_id, path);
  return h;
}

ContactNetworkSnapshot decode_snapshot(std::string_view bytes, const std::string& name,
                                       std::optional<std::uint64_t> expected_run_id) {
  const std::size_t size = bytes.size();
  const SnapshotHeader h = decode_header(bytes, size, name);
  const std::uint64_t n = h.grain_count, v = h.vertex_count, c = h.contact_count;
  ContactNetworkSnapshot s;
  s.run_id = h.run_id;
  s.step = h.step;
  s.time = h.time;
  std::copy(h.wall_position, h.wall_position + 4, s.wall_position);
  Reader r(bytes, snapshot_header_bytes);
  if (std::memcmp(bytes.data() + size - snapshot_trailer_bytes, snapshot_end_marker, 8) != 0)
    refuse(name, "corrupt: end marker \"SNAP_END\" missing");
  std::uint32_t stored;
  std::memcpy(&stored, bytes.data() + size - 4, 4);
  const std::uint32_t computed = crc32_ieee(bytes.data(), size - 4);
  if (stored != computed)
    refuse(name, "checksum mismatch (stored " + hex32(stored) + ", computed " + hex32(computed) +
                     "): the file is corrupt");
  check_run_id(h, expected_run_id, name);

  r.array(s.centre, n);
  r.array(s.rotation, n);
  r.array(s.velocity, n);
  r.array(s.angular_velocity, n);
  r.array(s.vertices, v);
  s.contacts.resize(c);
  for (auto& k : s.contacts)
    r.bytes(k.point.data(), sizeof(Vec2));
  for (auto& k : s.contacts)
    r.bytes(k.normal.data(), sizeof(Vec2));
  for (auto& k : s.contacts)
    r.bytes(k.force.data(), sizeof(Vec2));
  for (auto& k : s.contacts)
    k.overlap_area = r.value<double>();
  r.array(s.vertex_offset, n + 1);
  for (auto& k : s.contacts)
    k.i = r.value<std::int32_t>();
  for (auto& k : s.contacts)
    k.j = r.value<std::int32_t>();
  if (const auto err = snapshot_consistency_error(s); !err.empty())
    refuse(name, err);
  return s;
}

ContactNetworkSnapshot read_snapshot(const std::string& path,
                                     std::optional<std::uint64_t> expected_run_id) {
  std::ifstream in;
  const std::streamoff size = open_for_reading(path, in);
  std::string image(size > 0 ? static_cast<std::size_t>(size) : 0, '\0');
  if (size < 0 || !in.read(image.data(), size))
    refuse(path, std::string("read error: ") + std::strerror(errno));
  return decode_snapshot(image, path, expected_run_id);
}

} // namespace cosmic::micro
