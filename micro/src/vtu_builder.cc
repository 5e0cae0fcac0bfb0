#include "vtu_builder.h"

#include <cstdio>
#include <cstring>

namespace cosmic::micro::detail {

std::string xml_escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
    case '&':
      out += "&amp;";
      break;
    case '<':
      out += "&lt;";
      break;
    case '>':
      out += "&gt;";
      break;
    case '"':
      out += "&quot;";
      break;
    case '\'':
      out += "&apos;";
      break;
    default:
      out += c;
    }
  }
  return out;
}

std::string format_double(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::pair<const char*, std::size_t> VtuBuilder::Array::bytes() const {
  return std::visit(
      [](const auto& v) {
        using T = typename std::decay_t<decltype(v)>::value_type;
        return std::pair<const char*, std::size_t>(reinterpret_cast<const char*>(v.data()),
                                                   v.size() * sizeof(T));
      },
      values);
}

std::string VtuBuilder::finish() const {
  // Offsets of the blocks ("UInt64 byte count, bytes") relative to the byte after the '_'.
  std::vector<std::size_t> offsets;
  std::size_t appended = 0;
  for (const auto& a : arrays_) {
    offsets.push_back(appended);
    appended += sizeof(std::uint64_t) + a.bytes().second;
  }
  std::string x;
  x += "<?xml version=\"1.0\"?>\n"
       "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
       "header_type=\"UInt64\">\n"
       "  <UnstructuredGrid>\n";
  auto section = [&](const char* name, const char* indent) {
    bool open = false;
    for (std::size_t k = 0; k < arrays_.size(); ++k) {
      const auto& a = arrays_[k];
      if (a.section != name)
        continue;
      if (!open)
        x += std::string(indent) + "<" + name + ">\n";
      open = true;
      x += std::string(indent) + "  <DataArray type=\"" + a.type + "\" Name=\"" +
           xml_escape(a.name) + "\" NumberOfComponents=\"" + std::to_string(a.components) + "\"";
      if (a.section == "FieldData")
        x += " NumberOfTuples=\"" + std::to_string(a.tuples) + "\"";
      x += " format=\"appended\" offset=\"" + std::to_string(offsets[k]) + "\"/>\n";
    }
    if (open)
      x += std::string(indent) + "</" + name + ">\n";
  };
  section("FieldData", "    ");
  x += "    <Piece NumberOfPoints=\"" + std::to_string(points_) + "\" NumberOfCells=\"" +
       std::to_string(cells_) + "\">\n";
  section("CellData", "      ");
  section("Points", "      ");
  section("Cells", "      ");
  x += "    </Piece>\n"
       "  </UnstructuredGrid>\n"
       "  <AppendedData encoding=\"raw\">\n"
       "   _";
  const char tail[] = "\n  </AppendedData>\n</VTKFile>\n";
  x.reserve(x.size() + appended + sizeof tail);
  for (const auto& a : arrays_) {
    const auto [data, bytes] = a.bytes();
    const std::uint64_t header = bytes;
    x.append(reinterpret_cast<const char*>(&header), sizeof header);
    x.append(data, bytes);
  }
  x += tail;
  return x;
}

} // namespace cosmic::micro::detail
