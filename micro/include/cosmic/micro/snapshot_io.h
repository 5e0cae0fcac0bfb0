#pragma once
/// @file snapshot_io.h
/// Binary files of a ContactNetworkSnapshot (see snapshot.h), read back by coupling/ and by
/// scripts/cosmic_snapshot.py. The layout is also described in docs/snapshot-format.md.
///
/// Format version 1. All numbers little-endian; float64 is IEEE 754 binary64. N = grains,
/// V = polygon vertices (all grains), C = contacts. Offsets in bytes from the file start.
///
///     offset  size  type         field
///          0     8  char[8]      magic "COSMICSN"
///          8     4  uint32       format version (1)
///         12     4  uint32       reserved, 0
///         16     8  uint64       run_id
///         24     8  int64        step
///         32     8  float64      time [s]
///         40     8  uint64       N, grain count
///         48     8  uint64       V, vertex count
///         56     8  uint64       C, contact count
///         64    32  float64[4]   wall_position: x left, x right, y bottom, y top [m]
///         96                     arrays, in this order, without gaps:
///                   float64[N][2]  centre (mass centres) [m]
///                   float64[N]     rotation, accumulated since the start [rad], CCW
///                   float64[N][2]  velocity [m/s]
///                   float64[N]     angular_velocity [rad/s]
///                   float64[V][2]  vertices, world frame, CCW per grain [m]
///                   float64[C][2]  contact point [m]
///                   float64[C][2]  contact unit normal, from i towards j
///                   float64[C][2]  contact force acting on j [N/m]
///                   float64[C]     contact overlap area [m^2]
///                   int32[N+1]     vertex_offset: grain g owns vertices [off[g], off[g+1])
///                   int32[C]       contact grain i
///                   int32[C]       contact grain j, or -1 - w for wall w (0 L, 1 R, 2 B, 3 T)
///                   0 or 4 zero bytes, so that the trailer starts at a multiple of 8
///       S-12     8  char[8]      end marker "SNAP_END"
///        S-4     4  uint32       CRC-32 (IEEE 802.3, as zlib.crc32) of bytes [0, S-4)
///
/// Total size S = 96 + 8 (6N + 2V + 7C) + 4 (N + 1 + 2C) + padding + 12.
/// A reader checks, in this order: magic, version, size against the counts, end marker,
/// checksum, run_id (if one is expected), then the consistency of offsets and contact ids.

#include <cosmic/micro/crc32.h>
#include <cosmic/micro/snapshot.h>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace cosmic::micro {

inline constexpr char snapshot_magic[9] = "COSMICSN";
inline constexpr char snapshot_end_marker[9] = "SNAP_END";
inline constexpr std::uint32_t snapshot_format_version = 1;
inline constexpr std::size_t snapshot_header_bytes = 96;
inline constexpr std::size_t snapshot_trailer_bytes = 12;

/// Writes `s` to `path` atomically (write_file_atomically). Throws std::runtime_error naming
/// the file if the snapshot is inconsistent (see snapshot_consistency_error) or writing fails.
void write_snapshot(const std::string& path, const ContactNetworkSnapshot& s);

/// Reads a snapshot written by write_snapshot. Throws std::runtime_error naming the file and
/// saying what is wrong: cannot open, not a snapshot (bad magic), another format version,
/// truncated (expected vs actual size), corrupt (end marker or checksum), inconsistent counts,
/// or - when `expected_run_id` is given - a snapshot of another run.
ContactNetworkSnapshot read_snapshot(const std::string& path,
                                     std::optional<std::uint64_t> expected_run_id = {});

/// The header of a snapshot file: what a listing of many snapshots needs, without the arrays.
struct SnapshotHeader {
  std::uint32_t format_version = 0;
  std::uint64_t run_id = 0;
  std::int64_t step = 0;
  double time = 0; ///< [s]
  std::uint64_t grain_count = 0, vertex_count = 0, contact_count = 0;
  double wall_position[4] = {0, 0, 0, 0}; ///< x left, x right, y bottom, y top [m]
  std::uint64_t file_bytes = 0;           ///< size of the file the counts imply
};

/// Reads only the header (96 bytes) and checks magic, version, the counts and the file size
/// (so truncation is reported), but not the checksum or the arrays: use read_snapshot for the
/// data. Throws std::runtime_error naming the file, with the messages of read_snapshot.
SnapshotHeader read_snapshot_header(const std::string& path,
                                    std::optional<std::uint64_t> expected_run_id = {});

/// The file image of `s` (what write_snapshot writes). Throws if `s` is inconsistent.
std::string encode_snapshot(const ContactNetworkSnapshot& s);

/// Decodes a file image; `name` is used in error messages. Same checks as read_snapshot.
ContactNetworkSnapshot decode_snapshot(std::string_view bytes, const std::string& name,
                                       std::optional<std::uint64_t> expected_run_id = {});

/// Empty if `s` is consistent, else what is wrong: array sizes differing from grain_count(),
/// vertex_offset not of size N+1, not starting at 0, decreasing, or not ending at the vertex
/// count, contact ids out of range (i in [0, N), j in [0, N) or a wall -1..-4, i != j).
/// An empty snapshot may leave vertex_offset empty (it is written, and read back, as {0}).
std::string snapshot_consistency_error(const ContactNetworkSnapshot& s);

} // namespace cosmic::micro
