#pragma once
/// @file folder_lock.h
/// One run per output folder: `FolderLock` holds `<folder>/.cosmic-lock` (the app, its pid and
/// host) for the life of a run. A second run on the same folder is refused, naming the first,
/// while that process is alive; a lock left by a process that no longer exists on this host
/// (killed with -9, a crash) is recognised as stale and taken over.
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <signal.h>
#include <sstream>
#include <stdexcept>
#include <string>
#include <sys/types.h>
#include <unistd.h>

namespace cosmic::apps {

class FolderLock {
public:
  /// Creates `folder` if needed and takes its lock. Throws std::runtime_error if another live
  /// process holds it, or if it is held from another host (then it cannot be checked).
  FolderLock(const std::filesystem::path& folder, const std::string& app)
      : path_(folder / ".cosmic-lock") {
    std::filesystem::create_directories(folder);
    const std::string me = app + " " + std::to_string(::getpid()) + " " + host();
    for (int attempt = 0; attempt < 2; ++attempt) {
      const int fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
      if (fd >= 0) {
        const std::string line = me + "\n";
        const bool ok = ::write(fd, line.data(), line.size()) == ssize_t(line.size());
        ::close(fd);
        if (!ok)
          throw std::runtime_error("cannot write the lock '" + path_.string() + "'");
        held_ = true;
        return;
      }
      if (errno != EEXIST)
        throw std::runtime_error("cannot create the lock '" + path_.string() +
                                 "': " + std::strerror(errno));
      std::string holder_app, holder_host;
      long pid = 0;
      std::ifstream(path_) >> holder_app >> pid >> holder_host;
      if (holder_host != host() || pid <= 0)
        throw std::runtime_error("output folder '" + folder.string() + "' is locked by " +
                                 holder_app + " (pid " + std::to_string(pid) + ") on host '" +
                                 holder_host + "'; if no such run is alive, remove " +
                                 path_.string());
      if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM)
        throw std::runtime_error("output folder '" + folder.string() + "' is in use by " +
                                 holder_app + " (pid " + std::to_string(pid) +
                                 "); wait for it to end or choose another folder");
      std::filesystem::remove(path_); // stale: its process is gone
    }
    throw std::runtime_error("cannot take the lock '" + path_.string() + "'");
  }
  ~FolderLock() {
    if (held_) {
      std::error_code ec;
      std::filesystem::remove(path_, ec);
    }
  }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

private:
  static std::string host() {
    char name[256] = {};
    ::gethostname(name, sizeof name - 1);
    return name[0] ? name : "localhost";
  }
  std::filesystem::path path_;
  bool held_ = false;
};

} // namespace cosmic::apps
