#pragma once
/// @file crc32.h
/// CRC-32 checksum (IEEE 802.3 polynomial 0xEDB88320, reflected, initial and final XOR
/// 0xFFFFFFFF): the checksum of zlib, PNG and Python's zlib.crc32. crc32_ieee("123456789") is
/// 0xCBF43926.

#include <cstddef>
#include <cstdint>

namespace cosmic::micro {

/// CRC-32 of `bytes` bytes at `data`. Pass a previous result as `crc` to continue a running
/// checksum over several pieces (crc32_ieee(b, nb, crc32_ieee(a, na)) == CRC of a then b).
std::uint32_t crc32_ieee(const void* data, std::size_t bytes, std::uint32_t crc = 0);

} // namespace cosmic::micro
