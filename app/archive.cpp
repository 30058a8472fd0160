#include "archive.hpp"

#include "errors.hpp"

#include <bit>
#include <cstring>

namespace hmps {

// The values are copied as they lie in memory: that is the documented little-endian layout
// only on a little-endian machine.
static_assert(std::endian::native == std::endian::little,
              "the checkpoint format is little-endian; this build needs byte swapping");

namespace {

std::size_t entry_size(EntryType type) {
    switch (type) {
    case EntryType::f64:
    case EntryType::i64:
        return 8;
    case EntryType::i32:
        return 4;
    case EntryType::text:
        return 1;
    }
    return 0;
}

const char* type_name(EntryType type) {
    switch (type) {
    case EntryType::f64:
        return "f64";
    case EntryType::i64:
        return "i64";
    case EntryType::i32:
        return "i32";
    case EntryType::text:
        return "text";
    }
    return "unknown";
}

template <class T> void append(std::string& out, T value) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    out.append(bytes, sizeof(T));
}

} // namespace

std::uint64_t fnv1a(std::string_view bytes, std::uint64_t hash) {
    for (const char c : bytes) {
        hash ^= static_cast<unsigned char>(c);
        hash *= 0x100000001b3ULL;
    }
    return hash;
}

void ArchiveWriter::add_entry(std::string_view name, EntryType type, std::uint64_t count,
                              const void* data, std::size_t size) {
    append(body_, static_cast<std::uint16_t>(name.size()));
    body_.append(name);
    append(body_, static_cast<std::uint8_t>(type));
    append(body_, count);
    body_.append(static_cast<const char*>(data), size);
    ++entries_;
}

void ArchiveWriter::add(std::string_view name, std::span<const double> values) {
    add_entry(name, EntryType::f64, values.size(), values.data(), values.size_bytes());
}

void ArchiveWriter::add(std::string_view name, std::span<const long long> values) {
    static_assert(sizeof(long long) == 8);
    add_entry(name, EntryType::i64, values.size(), values.data(), values.size_bytes());
}

void ArchiveWriter::add(std::string_view name, std::span<const int> values) {
    static_assert(sizeof(int) == 4);
    add_entry(name, EntryType::i32, values.size(), values.data(), values.size_bytes());
}

void ArchiveWriter::add(std::string_view name, std::string_view text) {
    add_entry(name, EntryType::text, text.size(), text.data(), text.size());
}

std::string ArchiveWriter::bytes() const {
    std::string out(archive_magic, sizeof(archive_magic));
    append(out, version_);
    append(out, entries_);
    out += body_;
    append(out, fnv1a(out));
    return out;
}

ArchiveReader::ArchiveReader(std::string bytes, std::string origin, std::uint32_t version)
    : bytes_(std::move(bytes)), origin_(std::move(origin)) {
    const auto fail = [&](const std::string& what) {
        throw InputError(origin_ + ": " + what + "; allowed: a checkpoint written by hmps run " +
                         "--checkpoint-interval (format version " + std::to_string(version) + ")");
    };
    constexpr std::size_t header = sizeof(archive_magic) + 4 + 4, trailer = 8;
    if (bytes_.size() < header + trailer ||
        std::memcmp(bytes_.data(), archive_magic, sizeof(archive_magic)) != 0)
        fail("not an hmps checkpoint");
    const auto read = [&]<class T>(std::size_t& at, T& value) {
        if (at + sizeof(T) > bytes_.size() - trailer) fail("truncated checkpoint");
        std::memcpy(&value, bytes_.data() + at, sizeof(T));
        at += sizeof(T);
    };
    std::size_t at = sizeof(archive_magic);
    std::uint32_t file_version = 0, count = 0;
    read(at, file_version);
    if (file_version != version)
        fail("format version " + std::to_string(file_version) + ", this hmps reads version " +
             std::to_string(version));
    std::uint64_t stored_hash = 0;
    std::memcpy(&stored_hash, bytes_.data() + bytes_.size() - trailer, trailer);
    if (fnv1a(std::string_view(bytes_).substr(0, bytes_.size() - trailer)) != stored_hash)
        fail("damaged or truncated checkpoint (its hash does not match its content)");
    read(at, count);
    for (std::uint32_t e = 0; e < count; ++e) {
        std::uint16_t length = 0;
        read(at, length);
        if (at + length > bytes_.size() - trailer) fail("truncated checkpoint");
        std::string name = bytes_.substr(at, length);
        at += length;
        std::uint8_t type = 0;
        std::uint64_t values = 0;
        read(at, type);
        read(at, values);
        const std::size_t size = entry_size(static_cast<EntryType>(type));
        if (size == 0) fail("entry " + name + " has an unknown type " + std::to_string(type));
        if (values > (bytes_.size() - trailer - at) / size) fail("truncated checkpoint");
        entries_[name] = Entry{static_cast<EntryType>(type), values, at};
        at += values * size;
    }
    if (at != bytes_.size() - trailer) fail("damaged checkpoint (bytes after the last entry)");
}

const ArchiveReader::Entry& ArchiveReader::entry(std::string_view name, EntryType type) const {
    const auto found = entries_.find(name);
    if (found == entries_.end())
        throw InputError(origin_ + ": checkpoint has no entry " + std::string(name) +
                         "; allowed: a checkpoint of the same kind of scene");
    if (found->second.type != type)
        throw InputError(origin_ + ": checkpoint entry " + std::string(name) + " is " +
                         type_name(found->second.type) + "; allowed: " + type_name(type));
    return found->second;
}

namespace {
template <class T>
std::vector<T> values_of(const std::string& bytes, std::size_t offset, std::uint64_t count) {
    std::vector<T> values(count);
    if (count > 0) std::memcpy(values.data(), bytes.data() + offset, count * sizeof(T));
    return values;
}
} // namespace

std::vector<double> ArchiveReader::f64(std::string_view name) const {
    const Entry& e = entry(name, EntryType::f64);
    return values_of<double>(bytes_, e.offset, e.count);
}

std::vector<long long> ArchiveReader::i64(std::string_view name) const {
    const Entry& e = entry(name, EntryType::i64);
    return values_of<long long>(bytes_, e.offset, e.count);
}

std::vector<int> ArchiveReader::i32(std::string_view name) const {
    const Entry& e = entry(name, EntryType::i32);
    return values_of<int>(bytes_, e.offset, e.count);
}

std::string ArchiveReader::text(std::string_view name) const {
    const Entry& e = entry(name, EntryType::text);
    return bytes_.substr(e.offset, e.count);
}

double ArchiveReader::scalar(std::string_view name) const {
    const std::vector<double> values = f64(name);
    if (values.size() != 1)
        throw InputError(origin_ + ": checkpoint entry " + std::string(name) + " has " +
                         std::to_string(values.size()) + " values; allowed: 1");
    return values[0];
}

long long ArchiveReader::integer(std::string_view name) const {
    const std::vector<long long> values = i64(name);
    if (values.size() != 1)
        throw InputError(origin_ + ": checkpoint entry " + std::string(name) + " has " +
                         std::to_string(values.size()) + " values; allowed: 1");
    return values[0];
}

} // namespace hmps
