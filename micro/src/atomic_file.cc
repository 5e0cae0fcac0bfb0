#include <cerrno>
#include <cosmic/micro/atomic_file.h>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <regex>
#include <stdexcept>
#include <streambuf>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

namespace cosmic::micro {
namespace {

std::string errno_text(int err) {
  return std::strerror(err);
}

[[noreturn]] void fail(const std::string& what, const std::string& path, int err) {
  throw std::runtime_error(what + " '" + path + "': " + errno_text(err));
}

/// An output streambuf over a POSIX file descriptor with its own buffer. Remembers the errno
/// of the first failed write so the caller can report it.
class FdStreambuf : public std::streambuf {
public:
  explicit FdStreambuf(int fd) : fd_(fd), buffer_(1 << 16) {
    setp(buffer_.data(), buffer_.data() + buffer_.size());
  }
  int error() const { return error_; }

protected:
  int_type overflow(int_type ch) override {
    if (!drain())
      return traits_type::eof();
    if (!traits_type::eq_int_type(ch, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(ch);
      pbump(1);
    }
    return traits_type::not_eof(ch);
  }
  int sync() override { return drain() ? 0 : -1; }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (n >= static_cast<std::streamsize>(buffer_.size())) {
      // Large blocks bypass the buffer.
      if (!drain() || !write_all(s, static_cast<std::size_t>(n)))
        return 0;
      return n;
    }
    return std::streambuf::xsputn(s, n);
  }

private:
  bool drain() {
    const auto n = static_cast<std::size_t>(pptr() - pbase());
    if (n > 0 && !write_all(pbase(), n))
      return false;
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return true;
  }
  bool write_all(const char* s, std::size_t n) {
    if (error_ != 0)
      return false;
    while (n > 0) {
      const ssize_t w = ::write(fd_, s, n);
      if (w < 0) {
        if (errno == EINTR)
          continue;
        error_ = errno;
        return false;
      }
      s += w;
      n -= static_cast<std::size_t>(w);
    }
    return true;
  }

  int fd_;
  std::vector<char> buffer_;
  int error_ = 0;
};

std::string parent_folder(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos)
    return ".";
  if (slash == 0)
    return "/";
  return path.substr(0, slash);
}

/// Removes the temporary and closes its descriptor unless released.
struct TempGuard {
  std::string tmp;
  int fd = -1;
  bool armed = true;
  ~TempGuard() {
    if (fd >= 0)
      ::close(fd);
    if (armed)
      ::unlink(tmp.c_str());
  }
};

} // namespace

std::string atomic_temp_path(const std::string& path) {
  return path + ".tmp-" + std::to_string(static_cast<long>(::getpid()));
}

void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& writer) {
  TempGuard guard;
  guard.tmp = atomic_temp_path(path);
  guard.fd = ::open(guard.tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (guard.fd < 0) {
    guard.armed = false; // nothing was created
    fail("cannot create temporary file for", path, errno);
  }
  {
    FdStreambuf buf(guard.fd);
    std::ostream os(&buf);
    writer(os); // an exception propagates; the guard removes the temporary
    os.flush();
    if (buf.error() != 0)
      fail("cannot write", path, buf.error());
    if (!os)
      throw std::runtime_error("cannot write '" + path + "': output stream failed");
  }
  if (::fsync(guard.fd) != 0)
    fail("cannot fsync", path, errno);
  const int fd = guard.fd;
  guard.fd = -1;
  if (::close(fd) != 0)
    fail("cannot close", path, errno);
  if (::rename(guard.tmp.c_str(), path.c_str()) != 0)
    fail("cannot rename temporary file '" + guard.tmp + "' over", path, errno);
  guard.armed = false;
  // Make the rename durable; failure here does not invalidate the (already complete) file.
  const int dir = ::open(parent_folder(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

void write_file_atomically(const std::string& path, std::string_view bytes) {
  write_file_atomically(path, [&](std::ostream& os) {
    os.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  });
}

void remove_matching_files(const std::string& folder, const std::string& own) {
  namespace fs = std::filesystem;
  const std::regex pattern("(?:" + own + R"()(\.tmp-[0-9]+)?)");
  std::error_code ec;
  std::vector<fs::path> matching;
  for (const auto& e : fs::directory_iterator(folder, ec))
    if (e.is_regular_file() && std::regex_match(e.path().filename().string(), pattern))
      matching.push_back(e.path());
  for (const auto& f : matching)
    if (!fs::remove(f, ec) && ec)
      throw std::runtime_error("cannot remove '" + f.string() + "': " + ec.message());
}

} // namespace cosmic::micro
