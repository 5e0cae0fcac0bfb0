#include "common/expect_error.h"
#include "common/synthetic_snapshot.h"
#include "common/temp_dir.h"
#include "vtu_reader.h"

#include <chrono>
#include <cosmic/micro/vtk_output.h>
#include <filesystem>
#include <gtest/gtest.h>

using namespace cosmic::micro;
using namespace cosmic::test;

namespace {

VtuFile parse_file(const std::string& path) {
  try {
    return parse_vtu(read_all(path));
  } catch (const std::exception& e) {
    ADD_FAILURE() << path << ": " << e.what();
    return {};
  }
}

/// Checks the cell structure: number of arrays of each cell array, offsets, types.
void expect_cells(const VtuFile& f, const std::vector<double>& offsets, int type) {
  const auto& a = f.arrays;
  ASSERT_TRUE(a.count("connectivity") && a.count("offsets") && a.count("types"));
  EXPECT_EQ(a.at("offsets").values, offsets);
  EXPECT_EQ(a.at("types").values, std::vector<double>(f.cells, type));
  EXPECT_EQ(a.at("connectivity").values.size(), offsets.empty() ? 0u : offsets.back());
  for (std::size_t k = 0; k < a.at("connectivity").values.size(); ++k)
    EXPECT_EQ(a.at("connectivity").values[k], static_cast<double>(k));
  EXPECT_EQ(a.at("Points").components, 3);
  EXPECT_EQ(a.at("Points").values.size(), 3 * f.points);
}

void expect_point(const VtuFile& f, std::size_t p, const Vec2& x) {
  const auto& v = f.arrays.at("Points").values;
  EXPECT_EQ(v[3 * p], x.x()) << "point " << p;
  EXPECT_EQ(v[3 * p + 1], x.y()) << "point " << p;
  EXPECT_EQ(v[3 * p + 2], 0.0) << "point " << p;
}

} // namespace

TEST(VtkOutput, GrainsFileHasPolygonsAndCellData) {
  TempDir dir;
  const auto s = small_snapshot();
  write_grains_vtu(dir.file("grains.vtu"), s);
  const auto f = parse_file(dir.file("grains.vtu"));
  EXPECT_EQ(f.points, 12u);
  EXPECT_EQ(f.cells, 3u);
  expect_cells(f, {4, 7, 12}, 7);
  for (std::size_t k = 0; k < s.vertices.size(); ++k)
    expect_point(f, k, s.vertices[k]);
  const auto& a = f.arrays;
  EXPECT_EQ(a.at("id").type, "Int32");
  EXPECT_EQ(a.at("id").values, (std::vector<double>{0, 1, 2}));
  EXPECT_EQ(a.at("rotation").values, s.rotation);
  EXPECT_EQ(a.at("angular_velocity").values, s.angular_velocity);
  EXPECT_EQ(a.at("velocity").components, 3);
  EXPECT_EQ(a.at("velocity").values, (std::vector<double>{1e-3, -2e-3, 0, 0, -0.0, 0, 7, 8, 0}));
  EXPECT_EQ(a.at("TimeValue").values, std::vector<double>{s.time});
  EXPECT_EQ(a.at("Step").values, std::vector<double>{static_cast<double>(s.step)});
  EXPECT_EQ(dir.entry_count(), 1u);
}

TEST(VtkOutput, ContactsFileHasLinesFromCentreToCentreOrWall) {
  TempDir dir;
  const auto s = small_snapshot();
  write_contacts_vtu(dir.file("contacts.vtu"), s);
  const auto f = parse_file(dir.file("contacts.vtu"));
  EXPECT_EQ(f.points, 8u);
  EXPECT_EQ(f.cells, 4u);
  expect_cells(f, {2, 4, 6, 8}, 3);
  expect_point(f, 0, s.centre[0]);
  expect_point(f, 1, s.centre[1]);
  expect_point(f, 2, s.centre[2]);
  expect_point(f, 3, s.centre[0]);
  expect_point(f, 4, s.centre[0]);
  expect_point(f, 5, s.contacts[2].point); // left wall contact ends at the contact point
  expect_point(f, 7, s.contacts[3].point);
  const auto& a = f.arrays;
  EXPECT_EQ(a.at("is_wall").values, (std::vector<double>{0, 0, 1, 1}));
  EXPECT_EQ(a.at("j").values, (std::vector<double>{1, 0, -1, -3}));
  EXPECT_DOUBLE_EQ(a.at("force_magnitude").values[0], 10.0);
  EXPECT_DOUBLE_EQ(a.at("force_magnitude").values[1], s.contacts[1].force.norm());
  // Contact 1 has a tangential part: the normal force is its projection on n.
  const auto& c1 = s.contacts[1];
  const Vec2 fn = c1.force.dot(c1.normal) * c1.normal;
  EXPECT_DOUBLE_EQ(a.at("normal_force").values[3], fn.x());
  EXPECT_DOUBLE_EQ(a.at("normal_force").values[4], fn.y());
  EXPECT_EQ(a.at("normal_force").values[5], 0.0);
  EXPECT_NE(a.at("force").values[3], fn.x());
  EXPECT_EQ(a.at("overlap_area").values[3], 1e-6);
}

TEST(VtkOutput, EmptySnapshotGivesEmptyValidFiles) {
  TempDir dir;
  ContactNetworkSnapshot s;
  write_grains_vtu(dir.file("g.vtu"), s);
  write_contacts_vtu(dir.file("c.vtu"), s);
  for (const char* name : {"g.vtu", "c.vtu"}) {
    const auto f = parse_file(dir.file(name));
    EXPECT_EQ(f.points, 0u);
    EXPECT_EQ(f.cells, 0u);
    expect_cells(f, {}, 0);
  }
}

TEST(VtkOutput, InconsistentSnapshotIsRefusedNamingTheFile) {
  TempDir dir;
  auto s = small_snapshot();
  s.contacts[0].j = 99;
  expect_runtime_error([&] { write_contacts_vtu(dir.file("c.vtu"), s); },
                       {dir.file("c.vtu"), "contact 0"});
  s = small_snapshot();
  s.vertex_offset.back() = 13;
  expect_runtime_error([&] { write_grains_vtu(dir.file("g.vtu"), s); },
                       {dir.file("g.vtu"), "vertex_offset"});
  EXPECT_EQ(dir.entry_count(), 0u);
}

TEST(VtkOutput, BiaxialSizedFilesWriteQuickly) {
  TempDir dir;
  const auto s = grid_snapshot(35, 72);
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  write_grains_vtu(dir.file("grains.vtu"), s);
  const auto t1 = clock::now();
  write_contacts_vtu(dir.file("contacts.vtu"), s);
  const auto t2 = clock::now();
  const auto grains_bytes = encode_grains_vtu(s);
  const auto t3 = clock::now();
  const auto contacts_bytes = encode_contacts_vtu(s);
  const auto t4 = clock::now();
  const auto ms = [](auto d) { return std::chrono::duration<double, std::milli>(d).count(); };
  std::cout << s.grain_count() << " grains: grains.vtu "
            << std::filesystem::file_size(dir.file("grains.vtu")) << " bytes in " << ms(t1 - t0)
            << " ms; " << s.contacts.size() << " contacts: contacts.vtu "
            << std::filesystem::file_size(dir.file("contacts.vtu")) << " bytes in " << ms(t2 - t1)
            << " ms (incl. fsync); encoding alone " << ms(t3 - t2) << " + " << ms(t4 - t3)
            << " ms\n";
  EXPECT_EQ(grains_bytes, read_all(dir.file("grains.vtu")));
  EXPECT_EQ(contacts_bytes, read_all(dir.file("contacts.vtu")));
  const auto g = parse_file(dir.file("grains.vtu"));
  EXPECT_EQ(g.cells, s.grain_count());
  EXPECT_EQ(g.points, s.vertices.size());
  const auto c = parse_file(dir.file("contacts.vtu"));
  EXPECT_EQ(c.cells, s.contacts.size());
  EXPECT_LT(ms(t2 - t0), 2000.0); // loose guard only
}

TEST(PvdCollection, WritesReadsAndDropsEntries) {
  TempDir dir;
  const std::string path = dir.file("grains.pvd");
  PvdCollection pvd;
  pvd.add(0.0, "grains_000000.vtu");
  pvd.write(path);
  pvd.add(0.1, "grains_000100.vtu");
  pvd.add_and_write(1.0 / 3.0, "odd \"name\" & <more>.vtu", path, 1);
  EXPECT_EQ(dir.entry_count(), 1u);
  const std::string text = read_all(path);
  EXPECT_EQ(text.rfind("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\"", 0), 0u);
  EXPECT_NE(text.find("<DataSet timestep=\"0.10000000000000001\" group=\"\" part=\"0\" "
                      "file=\"grains_000100.vtu\"/>"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("odd &quot;name&quot; &amp; &lt;more&gt;.vtu"), std::string::npos);
  EXPECT_NE(text.find("</Collection>\n</VTKFile>\n"), std::string::npos);

  auto back = PvdCollection::read(path);
  ASSERT_EQ(back.entries().size(), 3u);
  EXPECT_EQ(back.entries()[1].time, 0.1);
  EXPECT_EQ(back.entries()[2].time, 1.0 / 3.0);
  EXPECT_EQ(back.entries()[2].file, "odd \"name\" & <more>.vtu");
  EXPECT_EQ(back.entries()[2].part, 1);
  EXPECT_EQ(back.xml(), text);
  back.drop_after(0.1);
  ASSERT_EQ(back.entries().size(), 2u);
  EXPECT_EQ(back.entries()[1].file, "grains_000100.vtu");
}

TEST(PvdCollection, ReadRefusesIncompleteFile) {
  TempDir dir;
  write_all(dir.file("bad.pvd"), "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\">\n");
  expect_runtime_error([&] { PvdCollection::read(dir.file("bad.pvd")); },
                       {dir.file("bad.pvd"), "not a complete"});
  expect_runtime_error([&] { PvdCollection::read(dir.file("none.pvd")); },
                       {dir.file("none.pvd"), "cannot open"});
}
