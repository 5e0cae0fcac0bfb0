#pragma once
/// @file atomic_file.h
/// Crash-safe file output: a file is either the complete new version or the previous one,
/// never a truncated mix.
///
/// The bytes go to a temporary `<path>.tmp-<pid>` in the target's folder (so the rename stays
/// on one file system), are flushed and fsync'ed, and the temporary is then renamed over the
/// target (atomic on POSIX). The folder is fsync'ed afterwards so the rename itself is durable.
/// On any failure the temporary is removed and the old target is left untouched.
/// The temporary's name depends on the process only: one writer per path at a time.

#include <functional>
#include <ostream>
#include <string>
#include <string_view>

namespace cosmic::micro {

/// Writes `path` atomically. `writer` receives a binary-mode std::ostream positioned at the
/// start of the (new, empty) file. Throws std::runtime_error naming the path and the errno
/// text if the temporary cannot be created, a write fails (e.g. disk full), fsync or the rename
/// fails, or the stream is in a failed state after `writer`. If `writer` throws, its exception
/// propagates unchanged after the temporary has been removed.
void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& writer);

/// Convenience overload: writes the given bytes atomically.
void write_file_atomically(const std::string& path, std::string_view bytes);

/// The temporary file name used for `path` by this process: `<path>.tmp-<pid>`.
std::string atomic_temp_path(const std::string& path);

/// Removes the regular files of `folder` whose whole names match `own` (an ECMAScript regular
/// expression: an app's own outputs), and the temporaries of atomic writes left of them;
/// nothing else. A missing folder is no error. Throws std::runtime_error if a removal fails.
void remove_matching_files(const std::string& folder, const std::string& own);

} // namespace cosmic::micro
