// --set KEY=VALUE: edits a parsed scene before it is validated, so an override is checked
// exactly like the same value written in the file.
#pragma once

#include <toml++/toml.h>

#include <optional>
#include <string>
#include <vector>

namespace hmps {

// Applies each "key.path=value" in order and returns the canonical key paths it set
// ("shell.spacing", "constraint[0].type"), so errors in those values can name --set.
// VALUE is read as a TOML value, or taken as a string when it is not one (so
// `model.rotations=finite` works). KEY must be a registry key; arrays of tables are indexed
// (constraint[0].type), and index == length appends an entry. Throws InputError.
std::vector<std::string> apply_overrides(toml::table& scene,
                                         const std::vector<std::string>& overrides);

struct KeyTable;

// The registry key an override names: "load[0].acceleration" is the load table's
// "acceleration" of entry 0; canonical is the key as apply_overrides() reports it.
struct KeyReference {
    const KeyTable* table = nullptr;
    std::string path;
    std::optional<std::size_t> index; // the entry of an array of tables
    std::string canonical;
};

// Throws InputError, as apply_overrides(), for a malformed or unknown key.
KeyReference key_reference(const std::string& key);

} // namespace hmps
