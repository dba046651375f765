// Reading whitespace-separated numeric text files (the KF-GINS layouts): one epoch per line,
// '#' starts a comment, blank lines are skipped. Every error names the file and the line.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace geotraj::client {

struct TextRow {
    int line_no = 0; // 1-based line in the file
    std::vector<double> values;
};

// All data rows of a file. Each must hold one of `column_counts` finite numbers, and all rows
// as many as the first one. Throws std::runtime_error: "cannot open FILE: reason",
// "FILE: no data", "FILE:12: expected 7 numbers, found 6", "FILE:12: not a number: 'abc'".
std::vector<TextRow> read_numeric_rows(const std::string &path, const std::vector<int> &column_counts);

// "FILE:LINE: what", the form of every error about one line of an input file.
std::runtime_error line_error(const std::string &path, int line_no, const std::string &what);

// A number as short as it can be printed exactly ("1234.5"), for messages.
std::string format_number(double v);

} // namespace geotraj::client
