#include <cosmic/fe2/source_specimen.h>
#include <cosmic/micro/biaxial.h>
#include <cosmic/micro/snapshot_io.h>
#include <filesystem>
#include <stdexcept>

namespace cosmic::fe2 {

const char* to_string(SourceOrigin o) {
  switch (o) {
  case SourceOrigin::dem_run:
    return "dem_biaxial run";
  case SourceOrigin::cache:
    return "cache";
  case SourceOrigin::consolidated_here:
    return "consolidated here";
  }
  return "?";
}

SourceSpecimen consolidated_specimen(const micro::BiaxialParameters& p,
                                     const std::string& dem_directory,
                                     const std::string& cache_path) {
  namespace fs = std::filesystem;
  const std::uint64_t id = micro::fnv1a64(p.fingerprint());
  SourceSpecimen out;
  const fs::path from_run = fs::path(dem_directory) / "snapshots" / "snapshot_0000.bin";
  if (!dem_directory.empty() && fs::exists(from_run)) {
    out.snapshot = micro::read_snapshot(from_run.string(), id); // refuses another run
    out.origin = SourceOrigin::dem_run;
    out.path = from_run.string();
  } else if (!cache_path.empty() && fs::exists(cache_path)) {
    out.snapshot = micro::read_snapshot(cache_path, id);
    out.origin = SourceOrigin::cache;
    out.path = cache_path;
  } else {
    micro::BiaxialTest test(p);
    test.check();
    while (test.stage() == micro::BiaxialTest::Stage::consolidation)
      test.advance();
    out.snapshot = test.sample().snapshot(id);
    out.origin = SourceOrigin::consolidated_here;
    out.path = cache_path;
    if (!cache_path.empty()) {
      fs::create_directories(fs::path(cache_path).parent_path());
      micro::write_snapshot(cache_path, out.snapshot);
    }
  }
  for (int k = 0; k < 4; ++k)
    out.box[k] = out.snapshot.wall_position[k];
  return out;
}

} // namespace cosmic::fe2
