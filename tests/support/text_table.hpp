// Reading the whitespace-separated numeric text files of the reference data (optionally
// gzip-compressed) in tests.
#pragma once

#include <string>
#include <vector>

namespace geotraj::test {

// All rows of a numeric text file; ".gz" files are read through `gzip -dc`.
// Throws std::runtime_error naming the file and line on anything that is not a number.
std::vector<std::vector<double>> read_numeric_table(const std::string &path);

// The path of a file in the shared reference data (../shared/data beside the checkout).
std::string shared_data(const std::string &relative);

} // namespace geotraj::test
