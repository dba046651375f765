#include "client/formats/rtklib_tag.hpp"

#include "client/formats/numeric_text.hpp"
#include "service/nav/time.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace geotraj::client {

namespace {

constexpr std::size_t kHeaderBytes = 64;               // TIMETAGH_LEN
constexpr std::size_t kStartBytes = 12;                // uint32 seconds + float64 fraction
constexpr int64_t kGpsEpochUnix_s = 315964800;         // 1980-01-06 00:00 as seconds since 1970
constexpr int64_t kLatestUnix_s = int64_t{4102444800}; // 2100-01-01
constexpr char kMagic[] = "TIMETAG RTKLIB";

uint64_t little_endian(const unsigned char *p, int bytes) {
    uint64_t v = 0;
    for (int i = bytes - 1; i >= 0; --i) {
        v = (v << 8) | p[i];
    }
    return v;
}

// The records with `position_bytes`, or empty when the length does not fit or they decrease.
std::vector<RtklibTimeTag::Record> records_of(const std::vector<unsigned char> &data, int position_bytes) {
    const std::size_t size = 4 + static_cast<std::size_t>(position_bytes);
    const std::size_t body = data.size() - kHeaderBytes - kStartBytes;
    std::vector<RtklibTimeTag::Record> out;
    if (body % size != 0) {
        return out;
    }
    for (std::size_t at = kHeaderBytes + kStartBytes; at < data.size(); at += size) {
        RtklibTimeTag::Record r;
        r.tick_ms = static_cast<uint32_t>(little_endian(&data[at], 4));
        r.position = little_endian(&data[at + 4], position_bytes);
        if (!out.empty() && (r.tick_ms < out.back().tick_ms || r.position < out.back().position)) {
            return {};
        }
        out.push_back(r);
    }
    return out;
}

} // namespace

RtklibTimeTag read_rtklib_tag(const std::string &path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
    }
    const std::vector<unsigned char> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) {
        throw std::runtime_error("cannot read " + path + ": " + std::strerror(errno));
    }
    if (data.size() < kHeaderBytes + kStartBytes || std::memcmp(data.data(), kMagic, sizeof kMagic - 1) != 0) {
        throw std::runtime_error(path + ": not an RTKLIB time tag file (no 64-byte \"TIMETAG RTKLIB\" header "
                                        "and start time)");
    }
    RtklibTimeTag tag;
    const char *version = reinterpret_cast<const char *>(data.data()) + sizeof kMagic;
    tag.version.assign(version, strnlen(version, kHeaderBytes - 4 - sizeof kMagic));
    tag.start_tick_ms = static_cast<uint32_t>(little_endian(&data[kHeaderBytes - 4], 4));

    const auto seconds = static_cast<int64_t>(little_endian(&data[kHeaderBytes], 4));
    double fraction = 0.0;
    std::memcpy(&fraction, &data[kHeaderBytes + 4], sizeof fraction); // IEEE 754, little-endian hosts
    if (seconds < kGpsEpochUnix_s || seconds > kLatestUnix_s || !(fraction >= 0.0 && fraction < 1.0)) {
        throw std::runtime_error(path + ": the start time (" + std::to_string(seconds) + " s + " +
                                 format_number(fraction) + " s since 1970) is not a time between 1980 and 2100");
    }
    tag.start_utime = (seconds - kGpsEpochUnix_s) * nav::kMicrosPerSecond + nav::s_to_utime(fraction);

    const std::vector<RtklibTimeTag::Record> four = records_of(data, 4);
    const std::vector<RtklibTimeTag::Record> eight = records_of(data, 8);
    if (data.size() == kHeaderBytes + kStartBytes) {
        throw std::runtime_error(path + ": no records after the start time (nothing was logged)");
    }
    if (four.empty() && eight.empty()) {
        throw std::runtime_error(path + ": the " + std::to_string(data.size() - kHeaderBytes - kStartBytes) +
                                 " bytes after the start time are not whole records of tick and file position "
                                 "(8 or 12 bytes) that never go back");
    }
    tag.position_bytes = four.empty() ? 8 : 4; // both fit: RTKLIB's 4-byte default
    tag.records = four.empty() ? eight : four;
    return tag;
}

TickClock::TickClock(const RtklibTimeTag &tag, const std::string &tag_path, const std::string &csv_path,
                     double first_tick_ms, double last_tick_ms)
    : start_utime_(tag.start_utime), first_tick_ms_(first_tick_ms), scale_(1.0) {
    const double tag_span_ms = tag.records.back().tick_ms;
    const double tick_span_ms = last_tick_ms - first_tick_ms;
    if (!(tick_span_ms > 0.0)) {
        throw std::runtime_error(csv_path + ": the ticks of the first and last rows (" + format_number(first_tick_ms) +
                                 ", " + format_number(last_tick_ms) + " ms) do not increase");
    }
    scale_ = tag_span_ms / tick_span_ms;
    if (std::abs(scale_ - 1.0) > 0.01) {
        throw std::runtime_error(csv_path + ": its ticks span " + format_number(tick_span_ms * 1e-3) +
                                 " s, the time tag " + tag_path + " " + format_number(tag_span_ms * 1e-3) +
                                 " s: more than 1 % apart, not the same recording");
    }
}

int64_t TickClock::utime(double tick_ms) const {
    return start_utime_ + static_cast<int64_t>(std::llround((tick_ms - first_tick_ms_) * scale_ * 1e3));
}

} // namespace geotraj::client
