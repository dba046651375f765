// The SBET trajectory file and its smrmsg file of standard deviations, the binary formats
// airborne lidar software reads (Applanix POSPac "Smoothed Best Estimate of Trajectory").
// Neither has a header; both are plain sequences of little-endian IEEE-754 float64 records.
//
// SBET, 17 values (136 bytes) per record:
//   GPS seconds of week; latitude, longitude (rad, WGS84); ellipsoidal height (m);
//   x, y, z velocity in the wander-angle local-level frame (m/s; North, East, Down when the
//   wander angle is 0); roll, pitch, platform heading (rad; true heading = platform heading
//   - wander angle); wander angle (rad); x, y, z body acceleration (m/s^2); x, y, z body
//   angular rate (rad/s).
// smrmsg, 10 values (80 bytes) per record:
//   GPS seconds of week; North, East, Down position RMS (m); North, East, Down velocity RMS
//   (m/s); roll, pitch, heading RMS in ARC-MINUTES.
#pragma once

#include "client/cli/output_file.hpp"

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace geotraj::client {

struct SbetRecord {
    double time_sow_s = 0.0;
    double lat_rad = 0.0;
    double lon_rad = 0.0;
    double alt_m = 0.0;
    double vel_x_mps = 0.0; // North when wander = 0
    double vel_y_mps = 0.0; // East
    double vel_z_mps = 0.0; // Down
    double roll_rad = 0.0;
    double pitch_rad = 0.0;
    double heading_rad = 0.0; // platform heading
    double wander_rad = 0.0;
    double acc_x_mps2 = 0.0; // body x, y, z
    double acc_y_mps2 = 0.0;
    double acc_z_mps2 = 0.0;
    double rate_x_radps = 0.0; // body x, y, z
    double rate_y_radps = 0.0;
    double rate_z_radps = 0.0;

    bool operator==(const SbetRecord &) const = default;
};

struct SmrmsgRecord {
    double time_sow_s = 0.0;
    double std_north_m = 0.0;
    double std_east_m = 0.0;
    double std_down_m = 0.0;
    double std_vel_north_mps = 0.0;
    double std_vel_east_mps = 0.0;
    double std_vel_down_mps = 0.0;
    double std_roll_arcmin = 0.0;
    double std_pitch_arcmin = 0.0;
    double std_heading_arcmin = 0.0;

    bool operator==(const SmrmsgRecord &) const = default;
};

inline constexpr std::size_t kSbetValues = 17;
inline constexpr std::size_t kSmrmsgValues = 10;

// Reads the records one at a time. Throws std::runtime_error "cannot open FILE: reason" and
// "FILE: N bytes is not a whole number of M-byte records" (checked on opening).
class SbetReader {
public:
    explicit SbetReader(const std::string &path);
    bool next(SbetRecord &record); // false after the last record
    int64_t records() const { return records_; }

private:
    std::shared_ptr<std::FILE> file_;
    std::string path_;
    int64_t records_ = 0;
};

class SmrmsgReader {
public:
    explicit SmrmsgReader(const std::string &path);
    bool next(SmrmsgRecord &record);
    int64_t records() const { return records_; }

private:
    std::shared_ptr<std::FILE> file_;
    std::string path_;
    int64_t records_ = 0;
};

// Whole files.
std::vector<SbetRecord> read_sbet(const std::string &path);
std::vector<SmrmsgRecord> read_smrmsg(const std::string &path);

// Writes records to an OutputFile (temporary name, renamed on commit()). Throws
// std::runtime_error "cannot write FILE: reason".
class SbetWriter {
public:
    explicit SbetWriter(const std::string &path) : out_(path) {}
    void write(const SbetRecord &record);
    void commit() { out_.commit(); }
    int64_t records() const { return records_; }

private:
    OutputFile out_;
    int64_t records_ = 0;
};

class SmrmsgWriter {
public:
    explicit SmrmsgWriter(const std::string &path) : out_(path) {}
    void write(const SmrmsgRecord &record);
    void commit() { out_.commit(); }
    int64_t records() const { return records_; }

private:
    OutputFile out_;
    int64_t records_ = 0;
};

} // namespace geotraj::client
