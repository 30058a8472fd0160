// Checkpoints of a run: DIR/checkpoints/NNNNNNNNN.ckpt (the step, zero-padded), each the whole
// state and everything recorded, and DIR/checkpoints/index.txt listing them in order. Every
// file is written under a temporary name and renamed into place. The layout and the reasons
// for it are in docs/checkpoint.md.
#pragma once

#include "archive.hpp"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace hmps {

// 1: the first layout (docs/checkpoint.md).
inline constexpr std::uint32_t checkpoint_format_version = 2;

// Which model a checkpoint belongs to, and how to build it again.
struct CheckpointIdentity {
    std::string scene_file; // absolute path
    std::vector<std::string> overrides;
    std::optional<double> until; // the run's --until, if any
    double interval = 0.0;       // s of simulated time between checkpoints
    std::string body;            // "shell" or "solid"
    std::uint64_t scene_hash = 0;
};

// FNV-1a over the scene file's bytes and each override (NUL-separated). Throws InputError
// when the file cannot be read.
std::uint64_t scene_hash(const std::string& scene_file, const std::vector<std::string>& overrides);

void add_identity(ArchiveWriter& archive, const CheckpointIdentity& identity);
CheckpointIdentity read_identity(const ArchiveReader& archive);

// Throws InputError, naming the checkpoint and the scene file, when the scene file's content
// or the overrides are not those the checkpoint was written from.
void require_same_scene(const CheckpointIdentity& identity, const std::string& origin);

struct CheckpointEntry {
    long long step = 0;
    double time = 0.0; // s
    std::string file;  // inside the checkpoint directory
};

// The checkpoint directory of an output directory.
inline std::filesystem::path checkpoint_directory(const std::filesystem::path& output) {
    return output / "checkpoints";
}

// DIR given to --resume or --from: the output directory of a run (DIR/checkpoints/index.txt)
// or its checkpoint directory itself. Throws InputError naming the flag when neither holds an
// index with at least one checkpoint.
std::filesystem::path find_checkpoints(const std::filesystem::path& directory,
                                       const std::string& flag);

// The index of a checkpoint directory, in step order. Throws InputError for a malformed one.
std::vector<CheckpointEntry> read_checkpoint_index(const std::filesystem::path& directory);

// A checkpoint file, parsed and verified (format, version, hash).
ArchiveReader read_checkpoint(const std::filesystem::path& file);

// Writes a run's checkpoints into one directory, keeping the index.
class CheckpointWriter {
  public:
    // Creates the directory. A new run (entries empty) replaces an earlier run's index (and
    // removes the checkpoints it listed) at once, so the index never mixes two runs; a resumed
    // run passes the entries up to the checkpoint it resumed from.
    CheckpointWriter(std::filesystem::path directory, std::vector<CheckpointEntry> entries = {});

    // The archive's bytes as the checkpoint of this step, then the index; InputError naming
    // the file when either cannot be written (the earlier files stay as they were).
    void write(long long step, double time, const std::string& bytes);

    const std::filesystem::path& directory() const { return directory_; }
    const std::vector<CheckpointEntry>& entries() const { return entries_; }
    // Bytes of the last checkpoint.
    std::size_t last_bytes() const { return last_bytes_; }

  private:
    void write_index() const;
    std::filesystem::path directory_;
    std::vector<CheckpointEntry> entries_;
    std::size_t last_bytes_ = 0;
};

} // namespace hmps
