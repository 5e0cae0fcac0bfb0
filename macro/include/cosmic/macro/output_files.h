#pragma once
/**
 * @file
 * Safe output: an output folder is never overwritten silently, and every file is written to
 * a temporary name and renamed, so a run that dies part-way leaves the files of its
 * converged steps complete and readable.
 */
#include <filesystem>
#include <mpi.h>
#include <string>
#include <vector>

namespace cosmic::macro {

/// Writes @p content to @p path through `path.tmp` + rename (atomic on POSIX file systems).
void write_file_atomically(const std::filesystem::path& path, const std::string& content);

/// Creates @p directory (collective; rank 0 touches the file system). Throws on every rank
/// if it exists and is not empty while @p overwrite is false, or if it cannot be created.
/// With @p overwrite, first removes the files of the folder whose names match one of @p own
/// (ECMAScript regular expressions: the app's own outputs), so that a failed or shorter run
/// leaves no old results beside its new ones; everything else in the folder stays.
void prepare_output_directory(const std::string& directory, bool overwrite, MPI_Comm comm,
                              const std::vector<std::string>& own = {});

} // namespace cosmic::macro
