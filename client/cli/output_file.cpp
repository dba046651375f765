#include "client/cli/output_file.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>

namespace geotraj::client {

namespace {

std::runtime_error write_error(const std::string &path, int err) {
    return std::runtime_error("cannot write " + path + ": " + std::strerror(err));
}

mode_t current_umask() {
    const mode_t m = ::umask(0);
    ::umask(m);
    return m;
}

} // namespace

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
    std::string templ = path_ + ".tmp-XXXXXX";
    const int fd = ::mkstemp(templ.data());
    if (fd < 0) {
        throw write_error(path_, errno);
    }
    temp_path_ = templ;
    ::fchmod(fd, 0666 & ~current_umask());
    file_ = ::fdopen(fd, "wb");
    if (file_ == nullptr) {
        const int err = errno;
        ::close(fd);
        ::unlink(temp_path_.c_str());
        throw write_error(path_, err);
    }
}

OutputFile::~OutputFile() {
    if (file_ != nullptr) {
        std::fclose(file_);
    }
    if (!committed_) {
        ::unlink(temp_path_.c_str());
    }
}

void OutputFile::check() const {
    if (file_ != nullptr && std::ferror(file_) != 0) {
        throw write_error(path_, errno != 0 ? errno : EIO);
    }
}

void OutputFile::close() {
    if (file_ == nullptr) {
        return;
    }
    check();
    const bool flushed = std::fflush(file_) == 0;
    const int err = errno;
    const bool closed = std::fclose(file_) == 0;
    file_ = nullptr;
    if (!flushed || !closed) {
        throw write_error(path_, flushed ? errno : err);
    }
}

void OutputFile::commit() {
    close();
    if (std::rename(temp_path_.c_str(), path_.c_str()) != 0) {
        throw write_error(path_, errno);
    }
    committed_ = true;
}

} // namespace geotraj::client
