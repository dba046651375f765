// --imu-format, --imu-units, --imu-columns, --imu-tag and --imu-time-fit of `geotraj adjust` and
// `geotraj import`: how the IMU text file is laid out (client/formats/imu_text_format.hpp).
#pragma once

#include "client/formats/imu_text_format.hpp"

#include <CLI/CLI.hpp>

#include <string>

namespace geotraj::client {

struct ImuFormatOptions {
    std::string quantity = "increments";
    std::string units;
    std::string columns = "sow,gx,gy,gz,ax,ay,az";
    std::string tag_path;
    std::string time_fit = "auto";
    ImuTextFormat format; // set when the command line has been parsed
};

// Adds the options to `sub`; once it is parsed, `o.format` holds them for the IMU file
// `imu_path` (a reference to the --imu option's string). A bad value or two options that do
// not go together are usage errors (exit 2) with one sentence.
void add_imu_format_options(CLI::App &sub, ImuFormatOptions &o, const std::string &imu_path);

} // namespace geotraj::client
