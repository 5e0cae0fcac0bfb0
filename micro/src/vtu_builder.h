#pragma once
/// @file vtu_builder.h
/// (private) Assembles a VTK XML UnstructuredGrid file with appended raw binary data:
/// every data array is one block "UInt64 byte count, bytes" after the '_' of <AppendedData>,
/// and its offset attribute is the block's position relative to the byte after the '_'.

#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace cosmic::micro::detail {

/// Escapes &, <, >, " and ' for an XML attribute value.
std::string xml_escape(const std::string& s);

/// Formats a double with round-trip precision.
std::string format_double(double v);

class VtuBuilder {
public:
  VtuBuilder(std::size_t points, std::size_t cells) : points_(points), cells_(cells) {}

  /// Adds a data array of `values.size() / components` tuples; `section` is one of FieldData,
  /// CellData, Points, Cells. The VTK type (Float64, Int64, Int32, UInt8) follows from T. The
  /// values are kept (moved in) until finish() copies them once into the file image.
  template <class T>
  void add(const std::string& section, const std::string& name, int components,
           std::vector<T> values) {
    Array a{section,          vtk_type<T>(), name, components, values.size() / components,
            std::move(values)};
    arrays_.push_back(std::move(a));
  }

  /// The complete file.
  std::string finish() const;

private:
  template <class T>
  static const char* vtk_type() {
    if constexpr (std::is_same_v<T, double>)
      return "Float64";
    else if constexpr (std::is_same_v<T, std::int64_t>)
      return "Int64";
    else if constexpr (std::is_same_v<T, std::int32_t>)
      return "Int32";
    else {
      static_assert(std::is_same_v<T, std::uint8_t>, "unsupported VTK array type");
      return "UInt8";
    }
  }

  struct Array {
    std::string section, type, name;
    int components;
    std::size_t tuples;
    std::variant<std::vector<double>, std::vector<std::int64_t>, std::vector<std::int32_t>,
                 std::vector<std::uint8_t>>
        values;
    /// The raw bytes of the values.
    std::pair<const char*, std::size_t> bytes() const;
  };
  std::size_t points_, cells_;
  std::vector<Array> arrays_;
};

} // namespace cosmic::micro::detail
