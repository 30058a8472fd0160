// A versioned little-endian binary of named arrays: the body of a checkpoint (the layout is in
// docs/checkpoint.md). Each entry is a name, a type (f64, i64, i32 or text) and its values;
// a trailing FNV-1a hash of everything before it catches a truncated or damaged file.
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hmps {

inline constexpr char archive_magic[8] = {'H', 'M', 'P', 'S', 'C', 'K', 'P', 'T'};

// 64-bit FNV-1a: a fast, deterministic content hash (not a cryptographic one).
std::uint64_t fnv1a(std::string_view bytes, std::uint64_t hash = 0xcbf29ce484222325ULL);

enum class EntryType : std::uint8_t { f64 = 1, i64 = 2, i32 = 3, text = 4 };

class ArchiveWriter {
  public:
    explicit ArchiveWriter(std::uint32_t version) : version_(version) {}
    void add(std::string_view name, std::span<const double> values);
    void add(std::string_view name, std::span<const long long> values);
    void add(std::string_view name, std::span<const int> values);
    void add(std::string_view name, std::string_view text);
    void add(std::string_view name, double value) { add(name, std::span<const double>(&value, 1)); }
    void add(std::string_view name, long long value) {
        add(name, std::span<const long long>(&value, 1));
    }
    // The whole file: header, entries, hash.
    std::string bytes() const;

  private:
    void add_entry(std::string_view name, EntryType type, std::uint64_t count, const void* data,
                   std::size_t size);
    std::uint32_t version_;
    std::uint32_t entries_ = 0;
    std::string body_;
};

class ArchiveReader {
  public:
    // Parses bytes read from `origin` (named in errors). Throws InputError for a file that is
    // not an archive, has another version than `version`, or is truncated or damaged.
    ArchiveReader(std::string bytes, std::string origin, std::uint32_t version);

    bool has(std::string_view name) const { return entries_.count(std::string(name)) > 0; }
    // Each throws InputError naming the origin and the entry when it is missing or of another
    // type (or, for the scalars, not of one value).
    std::vector<double> f64(std::string_view name) const;
    std::vector<long long> i64(std::string_view name) const;
    std::vector<int> i32(std::string_view name) const;
    std::string text(std::string_view name) const;
    double scalar(std::string_view name) const;
    long long integer(std::string_view name) const;
    const std::string& origin() const { return origin_; }

  private:
    struct Entry {
        EntryType type;
        std::uint64_t count;
        std::size_t offset; // of the values in bytes_
    };
    const Entry& entry(std::string_view name, EntryType type) const;
    std::string bytes_;
    std::string origin_;
    std::map<std::string, Entry, std::less<>> entries_;
};

} // namespace hmps
