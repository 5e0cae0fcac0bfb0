#pragma once
/// @file vtu_builder.h
/// (private) Assembles a VTK XML UnstructuredGrid file with appended raw binary data:
/// every data array is one block "UInt64 byte count, bytes" after the '_' of <AppendedData>,
/// and its offset attribute is the block's position relative to the byte after the '_'.

#include <cstdint>
#include <string>
#include <vector>

namespace cosmic::micro::detail {

/// Escapes &, <, >, " and ' for an XML attribute value.
std::string xml_escape(const std::string& s);

/// Formats a double with round-trip precision.
std::string format_double(double v);

class VtuBuilder {
public:
  VtuBuilder(std::size_t points, std::size_t cells) : points_(points), cells_(cells) {}

  /// Adds a data array; `section` is one of FieldData, CellData, Points, Cells. `type` is a VTK
  /// type name (Float64, Int64, Int32, UInt8). Returns the buffer to fill, of `bytes` bytes;
  /// it stays valid only until the next add().
  char* add(const std::string& section, const std::string& type, const std::string& name,
            int components, std::size_t tuples, std::size_t bytes);

  template <class T>
  T* add_typed(const std::string& section, const std::string& type, const std::string& name,
               int components, std::size_t tuples) {
    return reinterpret_cast<T*>(
        add(section, type, name, components, tuples, sizeof(T) * components * tuples));
  }

  /// The complete file.
  std::string finish() const;

private:
  struct Array {
    std::string section, type, name;
    int components;
    std::size_t tuples, offset;
  };
  std::size_t points_, cells_;
  std::vector<Array> arrays_;
  std::string appended_;
};

} // namespace cosmic::micro::detail
