#include "client/commands/map_frame_option.hpp"

#include "client/cli/output_file.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace geotraj::client {

void add_map_frame_options(CLI::App &sub, MapFrameSpec &spec) {
    sub.add_option("--crs", spec.crs,
                   "Projected CRS of the output: EPSG:CODE (e.g. EPSG:32632, UTM 32N), a PROJ string or WKT. Easting "
                   "is written first and northing second whatever the CRS's own axis order (PROJ's normalisation for "
                   "visualisation); also grid convergence and scale factor. A compound CRS (EPSG:32632+5773) gives "
                   "the heights too");
    sub.add_option("--height", spec.height,
                   "Heights: ellipsoidal (WGS84, the default), egm96 (EGM96 geoid, EPSG:5773, from PROJ's "
                   "egm96_15.gtx) or a vertical CRS EPSG:CODE whose grid PROJ has");
}

std::optional<MapFrame> map_frame_of(const MapFrameSpec &spec) {
    if (spec.crs.empty() && (spec.height.empty() || spec.height == "ellipsoidal")) {
        return std::nullopt;
    }
    return MapFrame(spec);
}

std::string prj_path_for(const std::string &out_path) {
    return std::filesystem::path(out_path).replace_extension(".prj").string();
}

void check_prj_path(const std::string &out_path) {
    if (std::filesystem::weakly_canonical(prj_path_for(out_path)) == std::filesystem::weakly_canonical(out_path)) {
        throw std::runtime_error("the .prj file of the CRS would overwrite " + out_path +
                                 ": give the CSV another extension");
    }
}

std::string write_prj(const MapFrame &frame, const std::string &out_path) {
    std::string path = prj_path_for(out_path);
    OutputFile out(path);
    const std::string wkt = frame.prj_wkt();
    std::fprintf(out.get(), "%s\n", wkt.c_str());
    out.check();
    out.commit();
    return path;
}

} // namespace geotraj::client
