#include "checkpoint.hpp"

#include "errors.hpp"
#include "number_format.hpp"
#include "output.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace hmps {
namespace fs = std::filesystem;

namespace {

constexpr const char* index_name = "index.txt";
constexpr const char* index_header = "hmps checkpoints 1";

std::string read_bytes(const fs::path& file, const std::string& what) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw InputError(file.string() + ": cannot read the " + what);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    return bytes.str();
}

std::string hash_text(std::uint64_t hash) {
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
    return text;
}

} // namespace

std::uint64_t scene_hash(const std::string& scene_file, const std::vector<std::string>& overrides) {
    std::uint64_t hash = fnv1a(read_bytes(scene_file, "scene file"));
    for (const std::string& assignment : overrides)
        hash = fnv1a(std::string_view("\0", 1), fnv1a(assignment, hash));
    return hash;
}

void add_identity(ArchiveWriter& archive, const CheckpointIdentity& identity) {
    archive.add("identity.scene_file", identity.scene_file);
    std::string overrides;
    for (const std::string& assignment : identity.overrides)
        overrides += assignment + '\n';
    archive.add("identity.overrides", overrides);
    archive.add("identity.scene_hash", hash_text(identity.scene_hash));
    archive.add("identity.until",
                std::span<const double>(identity.until ? &*identity.until : nullptr,
                                        identity.until ? 1 : 0));
    archive.add("identity.interval", identity.interval);
    archive.add("identity.body", identity.body);
}

CheckpointIdentity read_identity(const ArchiveReader& archive) {
    CheckpointIdentity identity;
    identity.scene_file = archive.text("identity.scene_file");
    std::istringstream overrides(archive.text("identity.overrides"));
    for (std::string line; std::getline(overrides, line);)
        identity.overrides.push_back(line);
    const std::string hash = archive.text("identity.scene_hash");
    char* end = nullptr;
    identity.scene_hash = std::strtoull(hash.c_str(), &end, 16);
    if (hash.size() != 16 || *end != '\0')
        throw InputError(archive.origin() + ": damaged checkpoint (identity.scene_hash)");
    const std::vector<double> until = archive.f64("identity.until");
    if (!until.empty()) identity.until = until.front();
    identity.interval = archive.scalar("identity.interval");
    identity.body = archive.text("identity.body");
    return identity;
}

void require_same_scene(const CheckpointIdentity& identity, const std::string& origin) {
    const std::uint64_t now = scene_hash(identity.scene_file, identity.overrides);
    if (now != identity.scene_hash)
        throw InputError(origin + ": the scene file " + identity.scene_file +
                         " changed since this checkpoint was written (content hash " +
                         hash_text(identity.scene_hash) + ", now " + hash_text(now) +
                         "); allowed: the scene file as it was, or a new run");
}

fs::path find_checkpoints(const fs::path& directory, const std::string& flag) {
    std::error_code error;
    fs::path found;
    for (const fs::path& candidate : {checkpoint_directory(directory), directory})
        if (fs::is_regular_file(candidate / index_name, error)) {
            found = candidate;
            break;
        }
    if (found.empty())
        throw InputError(flag + " " + directory.string() + ": no checkpoint index (" +
                         (checkpoint_directory(directory) / index_name).string() +
                         "); allowed: the output directory of hmps run --checkpoint-interval T");
    if (read_checkpoint_index(found).empty())
        throw InputError(flag + " " + directory.string() +
                         ": the run wrote no checkpoint yet; allowed: a run that reached its "
                         "first --checkpoint-interval");
    return found;
}

std::vector<CheckpointEntry> read_checkpoint_index(const fs::path& directory) {
    const fs::path file = directory / index_name;
    std::istringstream in(read_bytes(file, "checkpoint index"));
    std::string line;
    if (!std::getline(in, line) || line != index_header)
        throw InputError(file.string() +
                         ":1: not an hmps checkpoint index; allowed: a first "
                         "line \"" +
                         std::string(index_header) + "\"");
    std::vector<CheckpointEntry> entries;
    for (int number = 2; std::getline(in, line); ++number) {
        std::istringstream fields(line);
        CheckpointEntry entry;
        std::string time;
        if (!(fields >> entry.file >> entry.step >> time) ||
            (entries.size() > 0 && entry.step <= entries.back().step))
            throw InputError(file.string() + ":" + std::to_string(number) +
                             ": malformed entry; allowed: FILE STEP TIME, steps increasing");
        entry.time = std::strtod(time.c_str(), nullptr);
        entries.push_back(entry);
    }
    return entries;
}

ArchiveReader read_checkpoint(const fs::path& file) {
    return ArchiveReader(read_bytes(file, "checkpoint"), file.string(), checkpoint_format_version);
}

CheckpointWriter::CheckpointWriter(fs::path directory, std::vector<CheckpointEntry> entries)
    : directory_(std::move(directory)), entries_(std::move(entries)) {
    prepare_output_directory(directory_, "--checkpoint-interval");
    if (!entries_.empty()) return;
    std::error_code error;
    std::vector<CheckpointEntry> earlier;
    try {
        if (fs::is_regular_file(directory_ / index_name, error))
            earlier = read_checkpoint_index(directory_);
    } catch (const InputError&) {
        // An index we cannot read lists nothing we could remove.
    }
    write_index();
    for (const CheckpointEntry& entry : earlier)
        fs::remove(directory_ / entry.file, error);
}

void CheckpointWriter::write(long long step, double time, const std::string& bytes) {
    char name[32];
    std::snprintf(name, sizeof name, "%09lld.ckpt", step);
    write_files(directory_, {{name, bytes}});
    while (!entries_.empty() && entries_.back().step >= step)
        entries_.pop_back();
    entries_.push_back({step, time, name});
    write_index();
    last_bytes_ = bytes.size();
}

void CheckpointWriter::write_index() const {
    std::string text = std::string(index_header) + "\n";
    for (const CheckpointEntry& entry : entries_)
        text += entry.file + " " + std::to_string(entry.step) + " " +
                format_number(entry.time, "%.17g") + "\n";
    write_files(directory_, {{index_name, text}});
}

} // namespace hmps
