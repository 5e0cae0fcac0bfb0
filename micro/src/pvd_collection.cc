#include "vtu_builder.h"

#include <algorithm>
#include <cerrno>
#include <cosmic/micro/atomic_file.h>
#include <cosmic/micro/vtk_output.h>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace cosmic::micro {
namespace {

std::string xml_unescape(const std::string& s) {
  static const std::pair<const char*, char> entities[] = {
      {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
  std::string out;
  for (std::size_t k = 0; k < s.size();) {
    bool replaced = false;
    if (s[k] == '&')
      for (const auto& [text, c] : entities)
        if (s.compare(k, std::strlen(text), text) == 0) {
          out += c;
          k += std::strlen(text);
          replaced = true;
          break;
        }
    if (!replaced)
      out += s[k++];
  }
  return out;
}

/// Value of attribute `name` in the tag text, if present.
bool attribute(const std::string& tag, const std::string& name, std::string& value) {
  const std::string key = " " + name + "=\"";
  const auto start = tag.find(key);
  if (start == std::string::npos)
    return false;
  const auto begin = start + key.size();
  const auto end = tag.find('"', begin);
  if (end == std::string::npos)
    return false;
  value = xml_unescape(tag.substr(begin, end - begin));
  return true;
}

} // namespace

void PvdCollection::add(double time, const std::string& relative_file, int part) {
  entries_.push_back({time, relative_file, part});
}

void PvdCollection::drop_after(double t) {
  entries_.erase(
      std::remove_if(entries_.begin(), entries_.end(), [t](const Entry& e) { return e.time > t; }),
      entries_.end());
}

std::string PvdCollection::xml() const {
  std::string x = "<?xml version=\"1.0\"?>\n"
                  "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                  "  <Collection>\n";
  for (const auto& e : entries_)
    x += "    <DataSet timestep=\"" + detail::format_double(e.time) + "\" group=\"\" part=\"" +
         std::to_string(e.part) + "\" file=\"" + detail::xml_escape(e.file) + "\"/>\n";
  x += "  </Collection>\n"
       "</VTKFile>\n";
  return x;
}

void PvdCollection::write(const std::string& path) const {
  write_file_atomically(path, xml());
}

PvdCollection PvdCollection::read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw std::runtime_error("cannot open .pvd '" + path + "': " + std::strerror(errno));
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  if (text.find("<Collection>") == std::string::npos ||
      text.find("</Collection>") == std::string::npos)
    throw std::runtime_error("'" + path + "' is not a complete ParaView collection (.pvd)");
  PvdCollection c;
  for (auto pos = text.find("<DataSet "); pos != std::string::npos;
       pos = text.find("<DataSet ", pos + 1)) {
    const auto end = text.find("/>", pos);
    if (end == std::string::npos)
      throw std::runtime_error("'" + path + "': unterminated DataSet element");
    const std::string tag = text.substr(pos, end - pos);
    Entry e;
    std::string time, part;
    if (!attribute(tag, "timestep", time) || !attribute(tag, "file", e.file))
      throw std::runtime_error("'" + path + "': DataSet without timestep or file: " + tag);
    e.time = std::strtod(time.c_str(), nullptr);
    if (attribute(tag, "part", part))
      e.part = std::atoi(part.c_str());
    c.entries_.push_back(std::move(e));
  }
  return c;
}

} // namespace cosmic::micro
