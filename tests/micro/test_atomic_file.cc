#include "common/expect_error.h"
#include "common/temp_dir.h"

#include <cosmic/micro/atomic_file.h>
#include <csignal>
#include <filesystem>
#include <gtest/gtest.h>
#include <stdexcept>
#include <sys/resource.h>

using namespace cosmic::micro;
using cosmic::test::expect_runtime_error;
using cosmic::test::read_all;
using cosmic::test::TempDir;

TEST(AtomicFile, WritesContentAndLeavesNoTemporary) {
  TempDir dir;
  const std::string path = dir.file("out.bin");
  std::string bytes;
  for (int k = 0; k < 300000; ++k) // larger than the internal buffer, with NUL bytes
    bytes.push_back(static_cast<char>(k % 251));
  write_file_atomically(path, [&](std::ostream& os) {
    os << "head";
    os.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    os.put('!');
  });
  EXPECT_EQ(read_all(path), "head" + bytes + "!");
  EXPECT_EQ(dir.entry_count(), 1u);
  EXPECT_FALSE(std::filesystem::exists(atomic_temp_path(path)));
}

TEST(AtomicFile, ReplacesExistingFile) {
  TempDir dir;
  const std::string path = dir.file("out.txt");
  write_file_atomically(path, std::string_view("old content that is longer"));
  write_file_atomically(path, std::string_view("new"));
  EXPECT_EQ(read_all(path), "new");
  EXPECT_EQ(dir.entry_count(), 1u);
}

TEST(AtomicFile, ThrowingWriterLeavesOldFileAndNoTemporary) {
  TempDir dir;
  const std::string path = dir.file("out.txt");
  write_file_atomically(path, std::string_view("good"));
  EXPECT_THROW(write_file_atomically(path,
                                     [](std::ostream& os) {
                                       os << std::string(200000, 'x'); // partly on disk already
                                       throw std::logic_error("writer failed");
                                     }),
               std::logic_error);
  EXPECT_EQ(read_all(path), "good");
  EXPECT_EQ(dir.entry_count(), 1u);
}

TEST(AtomicFile, MissingFolderIsReportedWithPathAndErrno) {
  TempDir dir;
  const std::string path = dir.file("no/such/folder/out.txt");
  expect_runtime_error([&] { write_file_atomically(path, std::string_view("x")); },
                       {path, "No such file or directory"});
}

TEST(AtomicFile, RenameFailureIsReportedAndTemporaryRemoved) {
  TempDir dir;
  // The target is a non-empty folder: the temporary can be written but not renamed over it.
  const std::string path = dir.file("target");
  std::filesystem::create_directories(path + "/child");
  expect_runtime_error([&] { write_file_atomically(path, std::string_view("x")); },
                       {"rename", path});
  EXPECT_FALSE(std::filesystem::exists(atomic_temp_path(path)));
  EXPECT_TRUE(std::filesystem::is_directory(path + "/child"));
}

TEST(AtomicFile, WriteErrorIsReported) {
  // Simulate a full disk with a file size limit: write() then fails with EFBIG.
  TempDir dir;
  const std::string path = dir.file("big.bin");
  write_file_atomically(path, std::string_view("good"));
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  auto* old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = old;
  small.rlim_cur = 100000;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string msg;
  try {
    write_file_atomically(path, std::string(1000000, 'y'));
  } catch (const std::runtime_error& e) {
    msg = e.what();
  }
  setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_NE(msg.find("cannot write"), std::string::npos) << msg;
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_EQ(read_all(path), "good");
  EXPECT_EQ(dir.entry_count(), 1u);
}
