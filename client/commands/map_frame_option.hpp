// --crs and --height, the map frame of `geotraj export`, `pose` and `events`
// (client/trajectory/map_frame.hpp), and the .prj file that names it beside an output.
#pragma once

#include "client/trajectory/map_frame.hpp"

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

namespace geotraj::client {

void add_map_frame_options(CLI::App &sub, MapFrameSpec &spec);

// The frame the options ask for; none when neither was given (WGS84, ellipsoidal heights).
std::optional<MapFrame> map_frame_of(const MapFrameSpec &spec);

// The .prj file beside an output: its path with the extension replaced by .prj.
std::string prj_path_for(const std::string &out_path);

// Throws std::runtime_error when the .prj file would be the output itself (an output named
// *.prj), before anything is written.
void check_prj_path(const std::string &out_path);

// Writes the frame's WKT to prj_path_for(out_path) under a temporary name, renamed when
// complete; returns its path. Throws std::runtime_error "cannot write FILE: reason".
std::string write_prj(const MapFrame &frame, const std::string &out_path);

} // namespace geotraj::client
