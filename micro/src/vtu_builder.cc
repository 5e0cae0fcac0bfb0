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

char* VtuBuilder::add(const std::string& section, const std::string& type, const std::string& name,
                      int components, std::size_t tuples, std::size_t bytes) {
  arrays_.push_back({section, type, name, components, tuples, appended_.size()});
  const std::uint64_t header = bytes;
  const std::size_t start = appended_.size();
  appended_.resize(start + sizeof header + bytes);
  std::memcpy(&appended_[start], &header, sizeof header);
  return &appended_[start + sizeof header];
}

std::string VtuBuilder::finish() const {
  std::string x;
  x.reserve(appended_.size() + 4096);
  x += "<?xml version=\"1.0\"?>\n"
       "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
       "header_type=\"UInt64\">\n"
       "  <UnstructuredGrid>\n";
  auto section = [&](const char* name, const char* indent) {
    bool open = false;
    for (const auto& a : arrays_) {
      if (a.section != name)
        continue;
      if (!open)
        x += std::string(indent) + "<" + name + ">\n";
      open = true;
      x += std::string(indent) + "  <DataArray type=\"" + a.type + "\" Name=\"" +
           xml_escape(a.name) + "\" NumberOfComponents=\"" + std::to_string(a.components) + "\"";
      if (a.section == std::string("FieldData"))
        x += " NumberOfTuples=\"" + std::to_string(a.tuples) + "\"";
      x += " format=\"appended\" offset=\"" + std::to_string(a.offset) + "\"/>\n";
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
  x += appended_;
  x += "\n  </AppendedData>\n"
       "</VTKFile>\n";
  return x;
}

} // namespace cosmic::micro::detail
