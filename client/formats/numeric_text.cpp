#include "client/formats/numeric_text.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string_view>

namespace geotraj::client {

namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// "7", "7 or 13", "10 or 11".
std::string describe_counts(const std::vector<int> &counts) {
    std::string s;
    for (std::size_t i = 0; i < counts.size(); ++i) {
        s += (i == 0 ? "" : (i + 1 == counts.size() ? " or " : ", ")) + std::to_string(counts[i]);
    }
    return s;
}

} // namespace

double parse_number(std::string_view token, const std::string &path, int line_no) {
    std::string_view digits = token;
    if (digits.size() > 1 && digits.front() == '+') {
        digits.remove_prefix(1); // from_chars does not take a leading '+'
    }
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
    if (ec == std::errc::result_out_of_range || (ec == std::errc() && !std::isfinite(v))) {
        throw line_error(path, line_no, "not a finite number: '" + std::string(token) + "'");
    }
    if (ec != std::errc() || ptr != digits.data() + digits.size()) {
        throw line_error(path, line_no, "not a number: '" + std::string(token) + "'");
    }
    return v;
}

std::runtime_error line_error(const std::string &path, int line_no, const std::string &what) {
    return std::runtime_error(path + ":" + std::to_string(line_no) + ": " + what);
}

bool follows_in_time(const std::string &path, const TextRow &row, int64_t utime, const TextRow &previous,
                     int64_t previous_utime, std::size_t time_column) {
    if (utime > previous_utime) {
        return true;
    }
    if (utime == previous_utime &&
        std::equal(row.values.begin(), row.values.end(), previous.values.begin(), previous.values.end())) {
        return false;
    }
    throw line_error(path, row.line_no,
                     "time " + format_number(row.values[time_column]) +
                         (utime == previous_utime
                              ? " repeats line " + std::to_string(previous.line_no) + " with other values"
                              : " goes back from " + format_number(previous.values[time_column]) + " on line " +
                                    std::to_string(previous.line_no)));
}

std::string format_number(double v) {
    char buf[64];
    const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
    return ec == std::errc() ? std::string(buf, ptr) : std::to_string(v);
}

namespace {

// The numbers of one line (up to a '#'), separated by white space or one comma, into `values`
// (whose storage the next line reuses).
void parse_fields(std::string_view line, const std::string &path, int line_no, std::vector<double> &values) {
    std::string_view rest = line.substr(0, line.find('#'));
    values.clear();
    std::size_t i = 0;
    bool after_comma = false; // a field must follow
    while (true) {
        while (i < rest.size() && is_space(rest[i])) {
            ++i;
        }
        if (i == rest.size() || rest[i] == ',') {
            if (after_comma || (i < rest.size() && values.empty())) {
                throw line_error(path, line_no, "empty field between commas");
            }
            if (i == rest.size()) {
                return;
            }
            ++i;
            after_comma = true;
            continue;
        }
        const std::size_t start = i;
        while (i < rest.size() && !is_space(rest[i]) && rest[i] != ',') {
            ++i;
        }
        values.push_back(parse_number(rest.substr(start, i - start), path, line_no));
        after_comma = false;
    }
}

std::ifstream open_text(const std::string &path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
        throw std::runtime_error("cannot open " + path + ": it is a directory");
    }
    std::ifstream in(path);
    if (!in) {
        throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
    }
    return in;
}

// Every line, with a flag for the last one when the file does not end with a line end.
template <typename F> void for_each_line(std::ifstream &in, const std::string &path, F &&f) {
    std::string line;
    int line_no = 0;
    while (std::getline(in, line)) {
        ++line_no;
        f(line, line_no, in.eof());
    }
    if (in.bad()) {
        throw std::runtime_error("cannot read " + path + ": " + std::strerror(errno));
    }
}

bool is_blank(const std::string &line) {
    const std::string_view rest = std::string_view(line).substr(0, line.find('#'));
    for (const char c : rest) {
        if (!is_space(c)) {
            return false;
        }
    }
    return true;
}

} // namespace

void TextRows::reserve(std::size_t rows, std::size_t columns) {
    values_.reserve(rows * columns);
    line_no_.reserve(rows);
}

void TextRows::add(int line_no, const std::vector<double> &values) {
    if (line_no_.empty()) {
        columns_ = values.size();
    } else if (values.size() != columns_) {
        throw std::logic_error("TextRows::add: a row of " + std::to_string(values.size()) + " numbers among rows of " +
                               std::to_string(columns_));
    }
    values_.insert(values_.end(), values.begin(), values.end());
    line_no_.push_back(line_no);
}

namespace {

// Room for the rows of a file of `file_bytes` whose first data line was `line_bytes` long (with
// a quarter to spare: the numbers' lengths vary), so that a long file's rows are not copied
// over and over as they grow.
void reserve_for_file(TextRows &rows, const std::string &path, std::size_t line_bytes, std::size_t columns) {
    std::error_code ec;
    const auto file_bytes = std::filesystem::file_size(path, ec);
    if (!ec && line_bytes > 0) {
        rows.reserve(
            static_cast<std::size_t>(static_cast<double>(file_bytes) / static_cast<double>(line_bytes + 1) * 1.25) + 16,
            columns);
    }
}

} // namespace

TextRows read_numeric_rows(const std::string &path, const std::vector<int> &column_counts) {
    std::ifstream in = open_text(path);
    TextRows rows;
    std::vector<double> values;
    for_each_line(in, path, [&](const std::string &line, int line_no, bool) {
        parse_fields(line, path, line_no, values);
        const TextRow row{line_no, values};
        if (row.values.empty()) {
            return;
        }
        const int found = static_cast<int>(row.values.size());
        if (rows.empty()) {
            bool allowed = false;
            for (const int n : column_counts) {
                allowed = allowed || n == found;
            }
            if (!allowed) {
                throw line_error(path, line_no,
                                 "expected " + describe_counts(column_counts) + " numbers, found " +
                                     std::to_string(found));
            }
            reserve_for_file(rows, path, line.size(), values.size());
        } else if (found != static_cast<int>(rows.front().values.size())) {
            const std::size_t expected = rows.front().values.size();
            throw line_error(path, line_no,
                             "expected " + std::to_string(expected) + " numbers, found " + std::to_string(found) +
                                 (column_counts.size() > 1 ? " (line " + std::to_string(rows.front().line_no) +
                                                                 " has " + std::to_string(expected) + ")"
                                                           : std::string()));
        }
        rows.add(line_no, values);
    });
    if (rows.empty()) {
        throw std::runtime_error(path + ": no data");
    }
    return rows;
}

TextRows read_captured_rows(const std::string &path, int column_count, std::size_t *partial_lines) {
    std::ifstream in = open_text(path);
    TextRows rows;
    bool first = true;
    std::size_t partial = 0;
    std::vector<double> values;
    for_each_line(in, path, [&](const std::string &line, int line_no, bool unterminated) {
        if (is_blank(line)) {
            return;
        }
        if (first || unterminated) { // where the capture started, or stopped
            first = false;
            ++partial;
            return;
        }
        parse_fields(line, path, line_no, values);
        if (static_cast<int>(values.size()) != column_count) {
            throw line_error(path, line_no,
                             "expected " + std::to_string(column_count) + " numbers, found " +
                                 std::to_string(values.size()));
        }
        if (rows.empty()) {
            reserve_for_file(rows, path, line.size(), values.size());
        }
        rows.add(line_no, values);
    });
    if (rows.empty()) {
        throw std::runtime_error(path + ": no data (the first line and an unterminated last line of a captured "
                                        "stream are partial and not read)");
    }
    if (partial_lines != nullptr) {
        *partial_lines = partial;
    }
    return rows;
}

} // namespace geotraj::client
