#pragma once
/// @file vtk_output.h
/// ParaView output of a ContactNetworkSnapshot: VTK XML UnstructuredGrid (.vtu) files with
/// appended raw binary data (little-endian, UInt64 block headers), and a .pvd time collection.
/// All files are written atomically (write_file_atomically). Lengths in m, as in the snapshot;
/// points have z = 0. Each .vtu carries FieldData TimeValue (Float64, [s]) and Step (Int64).

#include <cosmic/micro/snapshot.h>
#include <string>
#include <vector>

namespace cosmic::micro {

/// Grains: one VTK_POLYGON cell (type 7) per grain through its world vertices (the points are
/// the snapshot's vertices, in order). Cell data: id (Int32, the grain index), rotation
/// (Float64, accumulated [rad]), velocity (Float64 x 3, [m/s], z = 0), angular_velocity
/// (Float64, [rad/s]). Throws std::runtime_error naming the file for an inconsistent snapshot
/// or a failed write.
void write_grains_vtu(const std::string& path, const ContactNetworkSnapshot& s);

/// Contact network: one VTK_LINE cell (type 3) per contact, two points per cell: from the
/// centre of grain i to the centre of grain j, or for a wall contact to the contact point.
/// Cell data: force_magnitude (Float64, |f| [N/m]), normal_force (Float64 x 3, (f.n) n [N/m]),
/// force (Float64 x 3, f acting on j [N/m]), overlap_area (Float64, [m^2]), is_wall (Int32,
/// 0/1), i and j (Int32, the snapshot's ids; j = -1 - wall for wall contacts).
void write_contacts_vtu(const std::string& path, const ContactNetworkSnapshot& s);

/// The file contents written by write_grains_vtu / write_contacts_vtu.
std::string encode_grains_vtu(const ContactNetworkSnapshot& s);
std::string encode_contacts_vtu(const ContactNetworkSnapshot& s);

/// A ParaView collection (.pvd) of time steps. Typical use: after writing each snapshot's .vtu,
/// add() it and write() the collection again, so that after a crash the .pvd on disk is valid
/// and lists every completed snapshot.
class PvdCollection {
public:
  struct Entry {
    double time = 0;  ///< [s]
    std::string file; ///< relative to the .pvd's folder
    int part = 0;     ///< several datasets of one time step get different parts
  };

  /// Appends an entry; `relative_file` is relative to the folder of the .pvd.
  void add(double time, const std::string& relative_file, int part = 0);

  /// Writes the collection atomically. Throws std::runtime_error naming the path on failure.
  void write(const std::string& path) const;

  /// add() then write(pvd_path): the usual call after each snapshot.
  void add_and_write(double time, const std::string& relative_file, const std::string& pvd_path,
                     int part = 0) {
    add(time, relative_file, part);
    write(pvd_path);
  }

  /// The XML that write() writes.
  std::string xml() const;

  /// Removes the entries with time > t (for a restart from a checkpoint at time t).
  void drop_after(double t);

  const std::vector<Entry>& entries() const { return entries_; }

  /// Reads a collection written by write(), e.g. to continue it after a restart. Throws
  /// std::runtime_error naming the file if it cannot be read or has no Collection element.
  static PvdCollection read(const std::string& path);

private:
  std::vector<Entry> entries_;
};

} // namespace cosmic::micro
