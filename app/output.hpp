// Result files: DIR/timeseries.csv and DIR/summary.json. Each is written as NAME.tmp and
// renamed into place only when every file was written completely, so a result is never
// half-written and a failed write never destroys an earlier result.
#pragma once

#include "summary.hpp"
#include "timeseries.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace hmps {

std::string timeseries_csv(const Timeseries& timeseries); // header row, %.10g values
std::string summary_json(const RunSummary& summary);      // %.17g numbers, NaN/inf as null

// Creates the directory and its parents; InputError, naming the flag that chose the directory,
// when it cannot be created or written.
void prepare_output_directory(const std::filesystem::path& directory,
                              const std::string& flag = "--out");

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
