// The event times file of `geotraj events`: formats, comments, and its errors.
#include "client/formats/event_times.hpp"

#include "client/cli/time_arg.hpp"
#include "service/nav/time.hpp"
#include "tests/support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace geotraj::client {
namespace {

template <class Fn> std::string error_of(Fn fn) {
    try {
        fn();
    } catch (const std::runtime_error &e) {
        return e.what();
    }
    return "no error";
}

TEST(EventTimes, SecondsOfWeekIsoCommentsAndBlankLines) {
    const std::string text = "# block 7\n"
                             "345612.250\n"
                             "\n"
                             "  345614.750   # second exposure\r\n"
                             "2026-01-05T12:34:56.5Z\n"
                             "\t#only a comment\n"
                             "345600";
    const std::vector<EventTime> ev = parse_event_times(text, 2400, "times.txt");
    ASSERT_EQ(ev.size(), 4U);
    EXPECT_EQ(ev[0].line, 2);
    EXPECT_EQ(ev[0].utime, nav::gps_to_utime(2400, 345612.25));
    EXPECT_TRUE(ev[0].gps_sow);
    EXPECT_EQ(ev[1].line, 4);
    EXPECT_EQ(ev[1].text, "345614.750");
    EXPECT_EQ(ev[1].utime, nav::gps_to_utime(2400, 345614.75));
    EXPECT_EQ(ev[2].line, 5);
    EXPECT_FALSE(ev[2].gps_sow);
    EXPECT_EQ(ev[2].utime, parse_time_arg("2026-01-05T12:34:56.5Z", std::nullopt));
    EXPECT_EQ(ev[3].line, 7);
    EXPECT_EQ(ev[3].utime, nav::gps_to_utime(2400, 345600.0));
}

TEST(EventTimes, LabelsAfterTheTime) {
    const std::string text = "345612.250 IMG_0412.JPG\n"
                             "345613.250\tstrip 2, image 7   # comment\n"
                             "2026-01-05T12:34:56.5Z   \n"
                             "abc def\n";
    EXPECT_EQ(error_of([&] { parse_event_times(text, 2400, "t.txt"); }),
              "t.txt line 4: bad time 'abc': neither GPS seconds of week nor UTC YYYY-MM-DDThh:mm:ss[.s]Z");
    const std::vector<EventTime> ev = parse_event_times(text.substr(0, text.rfind("abc")), 2400, "t.txt");
    ASSERT_EQ(ev.size(), 3U);
    EXPECT_EQ(ev[0].label, "IMG_0412.JPG");
    EXPECT_EQ(ev[0].text, "345612.250");
    EXPECT_EQ(ev[0].utime, nav::gps_to_utime(2400, 345612.25));
    EXPECT_EQ(ev[1].label, "strip 2, image 7");
    EXPECT_EQ(ev[1].utime, nav::gps_to_utime(2400, 345613.25));
    EXPECT_EQ(ev[2].label, "");
    EXPECT_FALSE(ev[2].gps_sow);
}

TEST(EventTimes, ErrorsNameTheFileAndLine) {
    EXPECT_EQ(error_of([] { parse_event_times("345612.25\nabc\n", 2400, "t.txt"); }),
              "t.txt line 2: bad time 'abc': neither GPS seconds of week nor UTC YYYY-MM-DDThh:mm:ss[.s]Z");
    EXPECT_EQ(error_of([] { parse_event_times("345612.25\n", std::nullopt, "t.txt"); }),
              "t.txt line 1: bad time '345612.25': GPS seconds of week need --gps-week (or give UTC as "
              "YYYY-MM-DDThh:mm:ssZ)");
    EXPECT_EQ(error_of([] { parse_event_times("# nothing\n\n", 2400, "t.txt"); }), "t.txt holds no event times");
    const test::TempDir dir;
    EXPECT_EQ(error_of([&] { read_event_times(dir.file("absent.txt"), 2400); }),
              "cannot read " + dir.file("absent.txt") + ": No such file or directory");
    EXPECT_EQ(error_of([&] { read_event_times(dir.path().string(), 2400); }),
              "cannot read " + dir.path().string() + ": Is a directory");
    const std::string path = dir.write("t.txt", "345612.25\n345613.25\n");
    EXPECT_EQ(read_event_times(path, 2400).size(), 2U);
}

} // namespace
} // namespace geotraj::client
