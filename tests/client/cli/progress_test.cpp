// The progress bar: its line format, silence when stderr is not a terminal, and drawing with
// '\r' on a real terminal (a pseudo-terminal).
#include "client/cli/progress.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <string>
#include <thread>
#include <unistd.h>

namespace {

using geotraj::client::format_count;
using geotraj::client::format_progress;
using geotraj::client::Progress;

TEST(Progress, LineFormat) {
    EXPECT_EQ(format_progress("export", 0, 200, "epochs", 0.0),
              "export [........................]   0.0%  0/200 epochs");
    EXPECT_EQ(format_progress("export", 50, 200, "epochs", 2.0),
              "export [######..................]  25.0%  50/200 epochs  25.0 epochs/s");
    EXPECT_EQ(format_progress("import", 720000, 720000, "samples", 4.0),
              "import [########################] 100.0%  720000/720000 samples  180.0k samples/s");
    // more done than the estimated total: clamped at 100 %
    EXPECT_EQ(format_progress("x", 30, 20, "", 0.01), "x [########################] 100.0%  30/20");
    // unknown total: count and rate only
    EXPECT_EQ(format_progress("wait", 12, 0, "s", 3.0), "wait  12 s  4.0 s/s");
}

TEST(Progress, CountFormat) {
    EXPECT_EQ(format_count(2.5), "2.5");
    EXPECT_EQ(format_count(9999.0), "9999");
    EXPECT_EQ(format_count(12345.0), "12.3k");
    EXPECT_EQ(format_count(4.56e6), "4.56M");
}

std::string read_file(std::FILE *f) {
    std::fflush(f);
    std::rewind(f);
    std::string s;
    for (int c = std::fgetc(f); c != EOF; c = std::fgetc(f)) {
        s.push_back(static_cast<char>(c));
    }
    return s;
}

TEST(Progress, QuietWhenNotATerminal) {
    std::FILE *f = std::tmpfile();
    ASSERT_NE(f, nullptr);
    {
        Progress bar("export", 1000, "epochs", f);
        EXPECT_FALSE(bar.enabled());
        for (int i = 0; i <= 1000; ++i) {
            bar.update(i);
            if (i == 500) {
                std::this_thread::sleep_for(Progress::min_redraw * 2);
            }
        }
        bar.finish();
    }
    EXPECT_EQ(read_file(f), "");
    std::fclose(f);
}

TEST(Progress, RedrawsAreRateLimited) {
    std::FILE *f = std::tmpfile();
    ASSERT_NE(f, nullptr);
    {
        Progress bar("export", 100, "epochs", f, true);
        for (int i = 1; i <= 100; ++i) { // far faster than 10 redraws a second: nothing drawn
            bar.update(i);
        }
        EXPECT_EQ(read_file(f), "");
        std::fseek(f, 0, SEEK_END);
        std::this_thread::sleep_for(Progress::min_redraw + std::chrono::milliseconds(20));
        bar.update(100); // the first update after the interval redraws
        const std::string one = read_file(f);
        EXPECT_EQ(one.rfind("\rexport [########################] 100.0%  100/100 epochs", 0), 0u) << one;
        std::fseek(f, 0, SEEK_END);
        bar.finish();
    }
    const std::string all = read_file(f);
    EXPECT_EQ(std::count(all.begin(), all.end(), '\r'), 2) << all;
    EXPECT_EQ(all.back(), '\n');
    std::fclose(f);
}

TEST(Progress, DrawsOnATerminal) {
    const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
    ASSERT_GE(master, 0);
    ASSERT_EQ(::grantpt(master), 0);
    ASSERT_EQ(::unlockpt(master), 0);
    const char *slave_name = ::ptsname(master);
    ASSERT_NE(slave_name, nullptr);
    std::FILE *tty = std::fopen(slave_name, "w");
    ASSERT_NE(tty, nullptr);
    {
        Progress bar("simulate", 10, "samples", tty);
        EXPECT_TRUE(bar.enabled());
        bar.update(10);
        bar.finish();
    }
    std::fclose(tty);
    std::string got;
    char buf[512];
    pollfd p{master, POLLIN, 0};
    while (::poll(&p, 1, 200) > 0 && (p.revents & POLLIN) != 0) {
        const ssize_t n = ::read(master, buf, sizeof buf);
        if (n <= 0) {
            break;
        }
        got.append(buf, static_cast<std::size_t>(n));
        if (got.find('\n') != std::string::npos) {
            break;
        }
    }
    ::close(master);
    EXPECT_EQ(got.rfind("\rsimulate [########################] 100.0%  10/10 samples", 0), 0u) << got;
}

} // namespace
