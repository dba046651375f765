// A fresh directory under the system temp dir for one test, removed with everything in it.
#pragma once

#include <stdlib.h> // mkdtemp

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace geotraj::test {

class TempDir {
public:
    TempDir() {
        std::string templ = (std::filesystem::temp_directory_path() / "geotraj-test-XXXXXX").string();
        if (mkdtemp(templ.data()) == nullptr) {
            throw std::runtime_error("cannot create a temp dir from " + templ);
        }
        path_ = templ;
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    TempDir(const TempDir &) = delete;
    TempDir &operator=(const TempDir &) = delete;

    const std::filesystem::path &path() const { return path_; }

    // The path of a file in the directory.
    std::string file(const std::string &name) const { return (path_ / name).string(); }

    // Writes text to a file in the directory; returns its path.
    std::string write(const std::string &name, const std::string &text) const {
        const std::string p = file(name);
        std::ofstream out(p, std::ios::binary);
        out << text;
        if (!out) {
            throw std::runtime_error("cannot write " + p);
        }
        return p;
    }

private:
    std::filesystem::path path_;
};

} // namespace geotraj::test
