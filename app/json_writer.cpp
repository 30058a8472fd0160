#include "json_writer.hpp"

#include "number_format.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace hmps {

std::string json_quoted(std::string_view text) {
    std::string quoted = "\"";
    for (char c : text) {
        switch (c) {
        case '"':
            quoted += "\\\"";
            break;
        case '\\':
            quoted += "\\\\";
            break;
        case '\n':
            quoted += "\\n";
            break;
        case '\t':
            quoted += "\\t";
            break;
        case '\r':
            quoted += "\\r";
            break;
        default:
            if (static_cast<unsigned char>(c) < 0x20) {
                char escaped[8];
                std::snprintf(escaped, sizeof escaped, "\\u%04x", static_cast<unsigned char>(c));
                quoted += escaped;
            } else {
                quoted += c;
            }
        }
    }
    return quoted + "\"";
}

void JsonWriter::raw(std::string_view text) {
    text_ += text;
}

void JsonWriter::new_line() {
    text_ += '\n';
    text_.append(2 * first_in_level_.size(), ' ');
}

void JsonWriter::before_value() {
    if (after_key_) {
        after_key_ = false;
        return;
    }
    if (first_in_level_.empty()) return; // the document's top value
    if (!first_in_level_.back()) raw(",");
    first_in_level_.back() = false;
    new_line();
}

JsonWriter& JsonWriter::key(std::string_view name) {
    before_value();
    raw(json_quoted(name) + ": ");
    after_key_ = true;
    return *this;
}

JsonWriter& JsonWriter::begin_object() {
    before_value();
    raw("{");
    first_in_level_.push_back(true);
    return *this;
}

JsonWriter& JsonWriter::close(char bracket) {
    const bool empty = first_in_level_.back();
    first_in_level_.pop_back();
    if (!empty) new_line();
    text_ += bracket;
    return *this;
}

JsonWriter& JsonWriter::end_object() {
    return close('}');
}

JsonWriter& JsonWriter::begin_array() {
    before_value();
    raw("[");
    first_in_level_.push_back(true);
    return *this;
}

JsonWriter& JsonWriter::end_array() {
    return close(']');
}

JsonWriter& JsonWriter::value(double number) {
    before_value();
    raw(std::isfinite(number) ? format_number(number, "%.17g") : "null");
    return *this;
}

JsonWriter& JsonWriter::value(long long number) {
    before_value();
    raw(std::to_string(number));
    return *this;
}

JsonWriter& JsonWriter::value(bool flag) {
    before_value();
    raw(flag ? "true" : "false");
    return *this;
}

JsonWriter& JsonWriter::value(std::string_view text) {
    before_value();
    raw(json_quoted(text));
    return *this;
}

JsonWriter& JsonWriter::value(std::span<const double> numbers) {
    before_value();
    raw("[");
    for (std::size_t i = 0; i < numbers.size(); ++i) {
        if (i > 0) raw(", ");
        raw(std::isfinite(numbers[i]) ? format_number(numbers[i], "%.17g") : "null");
    }
    raw("]");
    return *this;
}

JsonWriter& JsonWriter::null() {
    before_value();
    raw("null");
    return *this;
}

std::string JsonWriter::str() const {
    if (!first_in_level_.empty()) throw std::logic_error("JsonWriter: unclosed object or array");
    return text_ + "\n";
}

} // namespace hmps
