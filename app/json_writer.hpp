// A small JSON writer for the run summary: nested objects and arrays, two-space indents,
// numbers with %.17g (round-trip exact), NaN and infinities as null.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hmps {

// A JSON string literal of the text: quotes, backslashes and control characters escaped.
std::string json_quoted(std::string_view text);

class JsonWriter {
  public:
    // Inside an object each value needs a key first; inside an array it must not have one.
    JsonWriter& key(std::string_view name);

    JsonWriter& begin_object();
    JsonWriter& end_object();
    JsonWriter& begin_array();
    JsonWriter& end_array();

    JsonWriter& value(double number);
    JsonWriter& value(long long number);
    JsonWriter& value(int number) { return value(static_cast<long long>(number)); }
    JsonWriter& value(bool flag);
    JsonWriter& value(std::string_view text);
    JsonWriter& value(const char* text) { return value(std::string_view(text)); }
    JsonWriter& value(std::span<const double> numbers); // as an array on one line
    JsonWriter& null();

    // The document; all objects and arrays must be closed.
    std::string str() const;

  private:
    void before_value();
    JsonWriter& close(char bracket);
    void raw(std::string_view text);
    void new_line(); // and indent to the current depth

    std::string text_;
    std::vector<bool> first_in_level_; // one per open object or array
    bool after_key_ = false;
};

} // namespace hmps
