#include "tests/support/text_table.hpp"

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace geotraj::test {

namespace {

struct PipeCloser {
    void operator()(FILE *f) const { pclose(f); }
};

std::vector<double> parse_line(const std::string &line, const std::string &path, int line_no) {
    std::vector<double> row;
    const char *p = line.c_str();
    char *end = nullptr;
    while (true) {
        while (*p == ' ' || *p == '\t' || *p == ',' || *p == '\r' || *p == '\n') {
            ++p;
        }
        if (*p == '\0') {
            break;
        }
        const double v = std::strtod(p, &end);
        if (end == p) {
            throw std::runtime_error(path + ":" + std::to_string(line_no) + ": not a number: " + std::string(p));
        }
        row.push_back(v);
        p = end;
    }
    return row;
}

} // namespace

std::vector<std::vector<double>> read_numeric_table(const std::string &path) {
    const bool gz = path.size() > 3 && path.substr(path.size() - 3) == ".gz";
    std::unique_ptr<FILE, PipeCloser> pipe;
    FILE *f = nullptr;
    if (gz) {
        pipe.reset(popen(("gzip -dc '" + path + "'").c_str(), "r"));
        f = pipe.get();
    } else {
        f = std::fopen(path.c_str(), "r");
    }
    if (f == nullptr) {
        throw std::runtime_error("cannot open " + path);
    }
    std::vector<std::vector<double>> rows;
    std::string line;
    char buf[4096];
    int line_no = 0;
    while (std::fgets(buf, sizeof buf, f) != nullptr) {
        line = buf;
        ++line_no;
        auto row = parse_line(line, path, line_no);
        if (!row.empty()) {
            rows.push_back(std::move(row));
        }
    }
    if (!gz) {
        std::fclose(f);
    }
    if (rows.empty()) {
        throw std::runtime_error(path + ": no data (missing file or gzip failed)");
    }
    return rows;
}

std::string shared_data(const std::string &relative) { return std::string(GEOTRAJ_SHARED_DATA) + "/" + relative; }

} // namespace geotraj::test
