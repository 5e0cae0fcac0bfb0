#pragma once
/// @file checked_file.h
/// A binary file that is verified before use: an 8-character magic, a format version, the
/// payload's size and its CRC-32 (crc32.h) around one payload, written atomically
/// (atomic_file.h). Checkpoints use it: a truncated, corrupted or foreign file is refused with
/// a message, never read.
///
/// Layout: magic[8] | uint32 version | uint64 payload size | payload | uint32 CRC-32(payload).

#include <cstdint>
#include <functional>
#include <ostream>
#include <string>

namespace cosmic::micro {

/// Writes `path` atomically; `body` writes the payload.
void write_checked_file(const std::string& path, const char (&magic)[9], std::uint32_t version,
                        const std::function<void(std::ostream&)>& body);

/// The payload of `path`, after checking magic, version, size and checksum. Throws
/// std::runtime_error naming `what`, the path and the failed check.
std::string read_checked_file(const std::string& path, const char (&magic)[9],
                              std::uint32_t version, const std::string& what);

} // namespace cosmic::micro
