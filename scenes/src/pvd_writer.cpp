// ParaView collection file (.pvd): a list of (time, frame file) pairs.

#include <array>
#include <charconv>
#include <cmath>
#include <ostream>
#include <stdexcept>
#include <string>

#include "softcut/scenes/atomic_file.h"
#include "softcut/scenes/mesh_writer.h"

namespace softcut::scenes {
namespace {

std::string xml_attribute(const std::string& text) {
  std::string escaped;
  for (char c : text) {
    switch (c) {
      case '&': escaped += "&amp;"; break;
      case '<': escaped += "&lt;"; break;
      case '>': escaped += "&gt;"; break;
      case '"': escaped += "&quot;"; break;
      case '\'': escaped += "&apos;"; break;
      default: escaped += c;
    }
  }
  return escaped;
}

std::string shortest(double value) {
  std::array<char, 32> buffer;
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

}  // namespace

void write_pvd(const std::filesystem::path& file, std::span<const PvdEntry> entries) {
  for (const PvdEntry& entry : entries)
    if (!std::isfinite(entry.time))
      throw std::invalid_argument("write_pvd: frame " + entry.file + " has a non-finite time");
  write_file_atomically(file, [&](std::ostream& out) {
    out << "<?xml version=\"1.0\"?>\n"
           "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
           "  <Collection>\n";
    for (const PvdEntry& entry : entries)
      out << "    <DataSet timestep=\"" << shortest(entry.time) << "\" group=\"\" part=\"0\" file=\""
          << xml_attribute(entry.file) << "\"/>\n";
    out << "  </Collection>\n</VTKFile>\n";
  });
}

}  // namespace softcut::scenes
