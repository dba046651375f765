// RTKLIB's time-tag file: FILE.tag, written beside FILE when RTKLIB's stream server (str2str,
// rtknavi, the GNSS_IMU loggers built on them) logs a stream with the "::T" option, so that
// the stream can be replayed in time (RTKLIB 2.4.3 src/stream.c, openfile_/writefile). Binary,
// little-endian:
//   header   64 bytes: "TIMETAG RTKLIB <version>" padded with NUL; its last 4 bytes the
//            start tick (uint32, ms of the logging computer's tick counter);
//   start    the time the file was opened, RTKLIB's gtime_t on the GPS time scale: uint32
//            seconds since 1970-01-01 (GPST counted like Unix time, no leap seconds) and a
//            float64 fraction of a second (12 bytes);
//   records  to the end: uint32 tick (ms since the start) and the file position (bytes of the
//            stream written by then; uint32, or uint64 with the "::P=8" option), one per write.
// The position size is told from the length (whole records) and, when both fit, from the
// ticks and positions never decreasing.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace geotraj::client {

struct RtklibTimeTag {
    struct Record {
        uint32_t tick_ms = 0;  // ms since the start
        uint64_t position = 0; // bytes of the stream written by then
    };
    std::string version;         // "2.4.3", "EX", ... as the header says
    uint32_t start_tick_ms = 0;  // the logging computer's tick at the start
    int64_t start_utime = 0;     // µs on the GPS time scale
    int position_bytes = 4;      // 4 or 8
    std::vector<Record> records; // in file order
};

// Throws std::runtime_error naming the file: "cannot open", "not an RTKLIB time tag file",
// "N bytes after the start time are not whole records", a start before 1980 or after 2100,
// no records, a tick that goes back.
RtklibTimeTag read_rtklib_tag(const std::string &path);

// The times of a column of the logger's own millisecond ticks, placed by a time tag of the
// same recording: the first row at the tag's start, the last at its last record, the ticks in
// between scaled linearly (the logger's clock rate fitted to the logging computer's over the
// recording). Both ends can be late by the time one write takes (the tag's record interval);
// the positions are not used, because a text file's line ends may have changed since the
// capture (the walk in ../shared/data/real/rtk-walk-0827 was logged with CRLF, stored with LF).
class TickClock {
public:
    // `first_tick_ms`, `last_tick_ms`: the first and last rows' ticks. Throws
    // std::runtime_error naming `csv_path` when the ticks do not increase or do not span the
    // tag's time within 1 % (not the same recording).
    TickClock(const RtklibTimeTag &tag, const std::string &tag_path, const std::string &csv_path, double first_tick_ms,
              double last_tick_ms);
    int64_t utime(double tick_ms) const;
    // The logger's clock rate against the computer's, minus 1 (e.g. 9.7e-5).
    double rate_offset() const { return scale_ - 1.0; }

private:
    int64_t start_utime_;
    double first_tick_ms_;
    double scale_; // computer ms per logger ms
};

} // namespace geotraj::client
