// An output file written under a temporary name in the same folder and renamed to its real
// name only when complete (commit()), so a failed command never leaves a half-written file.
#pragma once

#include <cstdio>
#include <string>

namespace geotraj::client {

class OutputFile {
public:
    // Creates the temporary file (mode 0666 less the umask, like fopen). Throws
    // std::runtime_error "cannot write PATH: reason".
    explicit OutputFile(std::string path);
    ~OutputFile(); // closes and removes the temporary file unless committed
    OutputFile(const OutputFile &) = delete;
    OutputFile &operator=(const OutputFile &) = delete;

    const std::string &path() const { return path_; }
    // The file being written; for writers that open files themselves (lcm::LogFile), close()
    // it first and write to temp_path().
    std::FILE *get() const { return file_; }
    const std::string &temp_path() const { return temp_path_; }
    void close(); // flushes and closes the stream; throws "cannot write PATH: reason"

    // Throws "cannot write PATH: reason" when an earlier fprintf/fwrite failed.
    void check() const;
    // Closes and renames the temporary file to path().
    void commit();

private:
    std::string path_;
    std::string temp_path_;
    std::FILE *file_ = nullptr;
    bool committed_ = false;
};

} // namespace geotraj::client
