#include <cosmic/coupling/rev_output.h>
#include <cosmic/micro/atomic_file.h>
#include <iomanip>
#include <sstream>

namespace cosmic::coupling {

std::string rev_csv_header() {
  return "snapshot,step,eps22,index,grain,x0,y0,status,members,boundary,volume,T11,T12,T21,T22,"
         "m1,m2,M_norm,asymmetry,Msm1,Msm2,F1_imbalance,F2_imbalance,moment_imbalance";
}

void write_rev_csv_row(std::ostream& os, int snapshot, std::int64_t step, double eps22, int index,
                       int grain, const micro::Vec2& x0, const RevResult& r) {
  os << snapshot << ',' << step << ',' << eps22 << ',' << index << ',' << grain << ',' << x0.x()
     << ',' << x0.y() << ',' << static_cast<int>(r.status) << ',' << r.members << ','
     << r.boundary_particles << ',' << r.volume << ',' << r.stress(0, 0) << ',' << r.stress(0, 1)
     << ',' << r.stress(1, 0) << ',' << r.stress(1, 1) << ',' << r.couple_stress(0) << ','
     << r.couple_stress(1) << ',' << r.couple_stress_norm() << ',' << r.asymmetry() << ','
     << r.stress_moment(0) << ',' << r.stress_moment(1) << ',' << r.force_imbalance(0) << ','
     << r.force_imbalance(1) << ',' << r.moment_imbalance << '\n';
}

namespace {

template <class F>
void data_array(std::ostream& os, const char* type, const char* name, int components, std::size_t n,
                F value) {
  os << "<DataArray type=\"" << type << "\" Name=\"" << name << "\" NumberOfComponents=\""
     << components << "\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < n; ++k) {
    for (int c = 0; c < components; ++c)
      os << value(k, c) << ' ';
    os << '\n';
  }
  os << "</DataArray>\n";
}

} // namespace

void write_rev_vtu(const std::string& path, const micro::ContactNetworkSnapshot& s,
                   const std::vector<int>& basis, const RevResult* r, double time,
                   std::int64_t step) {
  const std::size_t n = basis.size();
  std::ostringstream os;
  os << std::setprecision(10);
  os << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
        "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<UnstructuredGrid>\n<FieldData>\n"
     << "<DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">"
     << time << "</DataArray>\n"
     << "<DataArray type=\"Int64\" Name=\"Step\" NumberOfTuples=\"1\" format=\"ascii\">" << step
     << "</DataArray>\n</FieldData>\n<Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << n
     << "\">\n<PointData Scalars=\"couple_stress_norm\">\n";
  // ParaView reads "nan" in ASCII arrays; REVs without averages show as NaN.
  data_array(os, "Int32", "grain", 1, n, [&](std::size_t k, int) { return basis[k]; });
  data_array(os, "Int32", "status", 1, n,
             [&](std::size_t k, int) { return static_cast<int>(r[k].status); });
  data_array(os, "Int32", "members", 1, n, [&](std::size_t k, int) { return r[k].members; });
  data_array(os, "Int32", "boundary_particles", 1, n,
             [&](std::size_t k, int) { return r[k].boundary_particles; });
  data_array(os, "Float64", "volume", 1, n, [&](std::size_t k, int) { return r[k].volume; });
  data_array(os, "Float64", "stress", 4, n,
             [&](std::size_t k, int c) { return r[k].stress(c / 2, c % 2); });
  data_array(os, "Float64", "couple_stress", 3, n,
             [&](std::size_t k, int c) { return c < 2 ? r[k].couple_stress(c) : 0.0; });
  data_array(os, "Float64", "couple_stress_norm", 1, n,
             [&](std::size_t k, int) { return r[k].couple_stress_norm(); });
  data_array(os, "Float64", "asymmetry", 1, n,
             [&](std::size_t k, int) { return r[k].asymmetry(); });
  os << "</PointData>\n<Points>\n";
  data_array(os, "Float64", "Points", 3, n,
             [&](std::size_t k, int c) { return c < 2 ? s.centre[basis[k]](c) : 0.0; });
  os << "</Points>\n<Cells>\n";
  data_array(os, "Int64", "connectivity", 1, n, [](std::size_t k, int) { return k; });
  data_array(os, "Int64", "offsets", 1, n, [](std::size_t k, int) { return k + 1; });
  data_array(os, "UInt8", "types", 1, n, [](std::size_t, int) { return 1; }); // VTK_VERTEX
  os << "</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  micro::write_file_atomically(path, os.str());
}

} // namespace cosmic::coupling
