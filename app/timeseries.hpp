// Sampled run history as a table: named columns, rows stored flat so appending a sample
// never allocates more than an amortised vector growth.
#pragma once

#include <span>
#include <string>
#include <vector>

namespace hmps {

struct Timeseries {
    std::vector<std::string> columns;
    std::vector<double> values; // row-major, columns.size() per row

    std::size_t rows() const { return columns.empty() ? 0 : values.size() / columns.size(); }
    std::span<const double> row(std::size_t i) const {
        return std::span<const double>(values).subspan(i * columns.size(), columns.size());
    }
};

} // namespace hmps
