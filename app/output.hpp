// Result files: DIR/timeseries.csv and DIR/summary.json. Each is written under a temporary
// name unique to the process (NAME.<pid>.<n>.tmp) and renamed into place only when every file was
// written completely, so a result is never half-written and a failed write never destroys an
// earlier result.
#pragma once

#include "summary.hpp"
#include "timeseries.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace hmps {

std::string timeseries_csv(const Timeseries& timeseries); // header row, %.10g values
std::string summary_json(const RunSummary& summary);      // %.17g numbers, NaN/inf as null

// Who writes into an output directory: only this run (--out, --frames, --vtk: locked), or
// other programs too (the folder of an -o FILE).
enum class DirectoryWriters { this_run_only, shared };

// Creates the directory and its parents; InputError, naming the flag that chose the directory,
// when it cannot be created or written. this_run_only: takes an exclusive advisory lock
// (flock) on the directory until release_output_locks(), and throws InputError naming the
// process when another one holds it.
void prepare_output_directory(const std::filesystem::path& directory,
                              const std::string& flag = "--out",
                              DirectoryWriters writers = DirectoryWriters::this_run_only);
// Releases every directory lock this process took (the end of a command).
void release_output_locks();

// InputError naming the flag when the file to write is an existing directory.
void check_output_file(const std::filesystem::path& file, const std::string& flag);

struct OutputFile {
    std::string name; // inside the directory
    std::string content;
};
// Throws InputError naming the file that could not be written; then no file was replaced.
void write_files(const std::filesystem::path& directory, const std::vector<OutputFile>& files);

// timeseries.csv and summary.json together.
void write_run_outputs(const std::filesystem::path& directory, const Timeseries& timeseries,
                       const RunSummary& summary);

} // namespace hmps
