// Reading numeric text files (the KF-GINS layouts, loggers' CSV): one epoch per line, numbers
// separated by white space or by one comma (with white space around it or not; an empty field
// between two commas is an error), '#' starts a comment, blank lines are skipped. Every error
// names the file and the line.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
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

// The rows of a file captured from a byte stream (a logger's serial output written by RTKLIB's
// stream server, with a time tag beside it): the capture starts and ends at whatever byte the
// stream was at, so the first line and an unterminated last line are partial records. They are
// skipped unread (a cut number can look whole: "17" of "-0.017") and counted in
// *partial_lines; every other row must hold `column_count` numbers.
std::vector<TextRow> read_captured_rows(const std::string &path, int column_count, std::size_t *partial_lines);

// Whether `row` (its time `utime`, its value `time_column` the time as written) may follow
// `previous` (time `previous_utime`) in a file of rows in time order: true when it is later,
// false when it repeats the previous row exactly (a record written twice, to be dropped and
// counted). Throws "FILE:LINE: time T repeats line P with other values" or "... goes back from
// T' on line P".
bool follows_in_time(const std::string &path, const TextRow &row, int64_t utime, const TextRow &previous,
                     int64_t previous_utime, std::size_t time_column = 0);

// One number of a text file (a leading '+' allowed). Throws "FILE:LINE: not a number: 'abc'" or
// "FILE:LINE: not a finite number: '1e999'".
double parse_number(std::string_view token, const std::string &path, int line_no);

// "FILE:LINE: what", the form of every error about one line of an input file.
std::runtime_error line_error(const std::string &path, int line_no, const std::string &what);

// A number as short as it can be printed exactly ("1234.5"), for messages.
std::string format_number(double v);

} // namespace geotraj::client
