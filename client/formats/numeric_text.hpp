// Reading numeric text files (the KF-GINS layouts, loggers' CSV): one epoch per line, numbers
// separated by white space or by one comma (with white space around it or not; an empty field
// between two commas is an error), '#' starts a comment, blank lines are skipped. Every error
// names the file and the line.
#pragma once

#include <cstddef>
#include <cstdint>
#include <iterator>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace geotraj::client {

// One data row: its line and its numbers (a view into the TextRows it belongs to).
struct TextRow {
    int line_no = 0; // 1-based line in the file
    std::span<const double> values;
};

// The data rows of a file, all with the same number of numbers, stored flat: 8 bytes a number
// and 4 a row, not a heap vector a row (a survey day at 400 Hz has 11.5 million rows).
class TextRows {
public:
    class const_iterator {
    public:
        using iterator_category = std::forward_iterator_tag;
        using value_type = TextRow;
        using difference_type = std::ptrdiff_t;
        using pointer = void;
        using reference = TextRow;
        const_iterator(const TextRows *rows, std::size_t i) : rows_(rows), i_(i) {}
        TextRow operator*() const { return (*rows_)[i_]; }
        const_iterator &operator++() {
            ++i_;
            return *this;
        }
        bool operator==(const const_iterator &o) const { return i_ == o.i_; }
        bool operator!=(const const_iterator &o) const { return i_ != o.i_; }

    private:
        const TextRows *rows_;
        std::size_t i_;
    };

    std::size_t size() const { return line_no_.size(); }
    bool empty() const { return line_no_.empty(); }
    std::size_t columns() const { return columns_; }
    TextRow operator[](std::size_t i) const { return {line_no_[i], {values_.data() + i * columns_, columns_}}; }
    TextRow front() const { return (*this)[0]; }
    TextRow back() const { return (*this)[size() - 1]; }
    const_iterator begin() const { return {this, 0}; }
    const_iterator end() const { return {this, size()}; }

    // Room for about `rows` rows of `columns` numbers.
    void reserve(std::size_t rows, std::size_t columns);
    // Appends a row; the first sets the number of columns, a row with another throws
    // std::logic_error (the readers check the counts first).
    void add(int line_no, const std::vector<double> &values);

private:
    std::size_t columns_ = 0;
    std::vector<double> values_;
    std::vector<int> line_no_;
};

// All data rows of a file. Each must hold one of `column_counts` finite numbers, and all rows
// as many as the first one. Throws std::runtime_error: "cannot open FILE: reason",
// "FILE: no data", "FILE:12: expected 7 numbers, found 6", "FILE:12: not a number: 'abc'".
TextRows read_numeric_rows(const std::string &path, const std::vector<int> &column_counts);

// The rows of a file captured from a byte stream (a logger's serial output written by RTKLIB's
// stream server, with a time tag beside it): the capture starts and ends at whatever byte the
// stream was at, so the first line and an unterminated last line are partial records. They are
// skipped unread (a cut number can look whole: "17" of "-0.017") and counted in
// *partial_lines; every other row must hold `column_count` numbers.
TextRows read_captured_rows(const std::string &path, int column_count, std::size_t *partial_lines);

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
