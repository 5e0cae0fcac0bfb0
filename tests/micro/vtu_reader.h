#pragma once
/// @file vtu_reader.h
/// A tiny reader of the .vtu files written by vtk_output (appended raw data, UInt64 headers),
/// for tests: checks the structure and returns each DataArray's decoded values.

#include <cstdint>
#include <cstring>
#include <gtest/gtest.h>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace cosmic::test {

struct VtuArray {
  std::string type;
  int components = 1;
  std::vector<double> values; ///< every type converted to double
};

struct VtuFile {
  std::size_t points = 0, cells = 0;
  std::map<std::string, VtuArray> arrays; ///< by Name
};

inline std::string xml_attribute(const std::string& tag, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const auto a = tag.find(key);
  if (a == std::string::npos)
    throw std::runtime_error("attribute " + name + " missing in " + tag);
  const auto b = tag.find('"', a + key.size());
  return tag.substr(a + key.size(), b - a - key.size());
}

inline std::size_t type_size(const std::string& t) {
  if (t == "Float64" || t == "Int64" || t == "UInt64")
    return 8;
  if (t == "Int32")
    return 4;
  if (t == "UInt8")
    return 1;
  throw std::runtime_error("unexpected type " + t);
}

inline double decode(const std::string& t, const char* p) {
  if (t == "Float64") {
    double v;
    std::memcpy(&v, p, 8);
    return v;
  }
  if (t == "Int64") {
    std::int64_t v;
    std::memcpy(&v, p, 8);
    return static_cast<double>(v);
  }
  if (t == "Int32") {
    std::int32_t v;
    std::memcpy(&v, p, 4);
    return v;
  }
  return static_cast<unsigned char>(*p);
}

/// Parses `text`; throws std::runtime_error (reported by the caller) if it is malformed.
inline VtuFile parse_vtu(const std::string& text) {
  const std::string open = "<AppendedData encoding=\"raw\">";
  const std::string close = "\n  </AppendedData>\n</VTKFile>\n";
  const auto app = text.find(open);
  if (text.rfind("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\"", 0) != 0 ||
      app == std::string::npos)
    throw std::runtime_error("not an appended UnstructuredGrid file");
  if (text.find("header_type=\"UInt64\"") > app || text.find("LittleEndian") > app)
    throw std::runtime_error("header type or byte order missing");
  const auto underscore = text.find('_', app + open.size());
  const std::size_t data = underscore + 1;
  if (text.size() < close.size() || text.compare(text.size() - close.size(), close.size(), close))
    throw std::runtime_error("file does not end with </AppendedData></VTKFile>");
  const std::size_t data_end = text.size() - close.size();
  const std::string header = text.substr(0, app);
  for (const char* tag : {"UnstructuredGrid", "Piece", "Points", "Cells"})
    if (header.find(std::string("</") + tag + ">") == std::string::npos)
      throw std::runtime_error(std::string("unclosed ") + tag);
  VtuFile f;
  const auto piece = header.find("<Piece ");
  const std::string piece_tag = header.substr(piece, header.find('>', piece) - piece);
  f.points = std::stoul(xml_attribute(piece_tag, "NumberOfPoints"));
  f.cells = std::stoul(xml_attribute(piece_tag, "NumberOfCells"));
  std::size_t expected_offset = 0; // blocks are contiguous, in header order
  for (auto p = header.find("<DataArray "); p != std::string::npos;
       p = header.find("<DataArray ", p + 1)) {
    const std::string tag = header.substr(p, header.find("/>", p) - p);
    VtuArray a;
    a.type = xml_attribute(tag, "type");
    a.components = std::stoi(xml_attribute(tag, "NumberOfComponents"));
    const std::size_t offset = std::stoul(xml_attribute(tag, "offset"));
    if (xml_attribute(tag, "format") != "appended")
      throw std::runtime_error("format not appended");
    std::uint64_t bytes;
    if (data + offset + 8 > data_end)
      throw std::runtime_error("offset beyond the data");
    std::memcpy(&bytes, &text[data + offset], 8);
    if (data + offset + 8 + bytes > data_end)
      throw std::runtime_error("block beyond the data");
    const std::size_t size = type_size(a.type);
    if (bytes % (size * a.components) != 0)
      throw std::runtime_error("block size not a multiple of the tuple size");
    for (std::size_t k = 0; k < bytes; k += size)
      a.values.push_back(decode(a.type, &text[data + offset + 8 + k]));
    expected_offset = std::max(expected_offset, offset + 8 + static_cast<std::size_t>(bytes));
    f.arrays[xml_attribute(tag, "Name")] = std::move(a);
  }
  if (data + expected_offset != data_end)
    throw std::runtime_error("appended data does not end with the last block");
  return f;
}

} // namespace cosmic::test
