#include "client/trajectory/map_frame.hpp"

#include <proj.h>
#include <proj_experimental.h>

#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

namespace geotraj::client {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

struct PjDeleter {
    void operator()(PJ *p) const { proj_destroy(p); }
};
using PjPtr = std::unique_ptr<PJ, PjDeleter>;

struct ContextDeleter {
    void operator()(PJ_CONTEXT *c) const { proj_context_destroy(c); }
};
using ContextPtr = std::unique_ptr<PJ_CONTEXT, ContextDeleter>;

struct ListDeleter {
    void operator()(PJ_OBJ_LIST *l) const { proj_list_destroy(l); }
};
using ListPtr = std::unique_ptr<PJ_OBJ_LIST, ListDeleter>;

struct FactoryDeleter {
    void operator()(PJ_OPERATION_FACTORY_CONTEXT *f) const { proj_operation_factory_context_destroy(f); }
};
using FactoryPtr = std::unique_ptr<PJ_OPERATION_FACTORY_CONTEXT, FactoryDeleter>;

// The operations from source to target PROJ knows, the most accurate first, never a ballpark
// one (a vertical ballpark leaves the ellipsoidal height unchanged and would pass it off as a
// geoid height); `grids` says what to do with those whose grid files are not installed.
ListPtr operations(PJ_CONTEXT *ctx, PJ *source, PJ *target, PROJ_GRID_AVAILABILITY_USE grids) {
    const FactoryPtr factory(proj_create_operation_factory_context(ctx, nullptr));
    proj_operation_factory_context_set_grid_availability_use(ctx, factory.get(), grids);
    proj_operation_factory_context_set_allow_ballpark_transformations(ctx, factory.get(), 0);
    return ListPtr(proj_create_operations(ctx, source, target, factory.get()));
}

std::string pj_name(const PJ *obj) {
    const char *n = proj_get_name(obj);
    return n != nullptr ? n : "unnamed";
}

bool is_projected(PJ_TYPE t) { return t == PJ_TYPE_PROJECTED_CRS; }

// A CRS from what the user typed: EPSG:CODE, WKT, or a PROJ string (made a CRS with
// +type=crs, as PROJ otherwise reads it as an operation).
PjPtr create_crs(PJ_CONTEXT *ctx, std::string text, const std::string &option) {
    if (text.rfind("+proj=", 0) == 0 && text.find("+type=crs") == std::string::npos) {
        text += " +type=crs";
    }
    PjPtr obj(proj_create(ctx, text.c_str()));
    if (!obj) {
        throw std::runtime_error(option + " '" + text + "' is not a coordinate reference system PROJ knows");
    }
    if (proj_is_crs(obj.get()) == 0) {
        throw std::runtime_error(option + " '" + text +
                                 "' is a coordinate operation, not a coordinate reference system");
    }
    return obj;
}

// The horizontal part of a CRS: itself, or the first component of a compound CRS.
PjPtr horizontal_part(PJ_CONTEXT *ctx, PJ *crs) {
    if (proj_get_type(crs) == PJ_TYPE_COMPOUND_CRS) {
        return PjPtr(proj_crs_get_sub_crs(ctx, crs, 0));
    }
    return PjPtr(proj_clone(ctx, crs));
}

// Refuses a projected CRS whose axes are not easting and northing (in either order): its axes
// must point east and north, or be named so (polar stereographic CRSs such as UPS give their
// easting and northing axes directions along meridians).
void check_axes(PJ_CONTEXT *ctx, PJ *horizontal, const std::string &text) {
    PjPtr cs(proj_crs_get_coordinate_system(ctx, horizontal));
    if (!cs) {
        throw std::runtime_error("--crs '" + text + "': PROJ gives no coordinate system for it");
    }
    std::set<std::string> kinds;
    const int n = proj_cs_get_axis_count(ctx, cs.get());
    for (int i = 0; i < n; ++i) {
        const char *name = nullptr;
        const char *direction = nullptr;
        proj_cs_get_axis_info(ctx, cs.get(), i, &name, nullptr, &direction, nullptr, nullptr, nullptr, nullptr);
        const std::string nm = name != nullptr ? name : "", dir = direction != nullptr ? direction : "";
        if (dir == "east" || nm == "Easting" || nm == "easting") {
            kinds.insert("east");
        } else if (dir == "north" || nm == "Northing" || nm == "northing") {
            kinds.insert("north");
        }
    }
    if (kinds.size() != 2) {
        throw std::runtime_error("--crs '" + text + "' (" + pj_name(horizontal) +
                                 ") does not have east and north axes; geotraj writes easting and northing only");
    }
}

// The grid files the best operation between two CRSs would need, those not installed.
std::vector<std::string> missing_grids(PJ_CONTEXT *ctx, PJ *source, PJ *target) {
    const ListPtr ops = operations(ctx, source, target, PROJ_GRID_AVAILABILITY_IGNORED);
    std::vector<std::string> grids;
    if (!ops || proj_list_get_count(ops.get()) == 0) {
        return grids;
    }
    PjPtr op(proj_list_get(ctx, ops.get(), 0));
    const int count = proj_coordoperation_get_grid_used_count(ctx, op.get());
    for (int i = 0; i < count; ++i) {
        const char *short_name = nullptr;
        int available = 0;
        proj_coordoperation_get_grid_used(ctx, op.get(), i, &short_name, nullptr, nullptr, nullptr, nullptr, nullptr,
                                          &available);
        if (available == 0 && short_name != nullptr) {
            grids.emplace_back(short_name);
        }
    }
    return grids;
}

} // namespace

struct MapFrame::Impl {
    ContextPtr ctx;
    PjPtr target;       // the output CRS (3D or compound)
    PjPtr projection;   // its map projection, (lon deg, lat deg) -> (E, N); null without one
    double a_m = 0.0;   // the projection's ellipsoid: semi-major axis
    double inv_f = 0.0; // and inverse flattening (0 for a sphere)
    PjPtr operation;    // EPSG:4979 -> target, normalised: (lon deg, lat deg, h) -> (x, y, height)
    bool projected = false;
    bool changes_height = false;
};

MapFrame::MapFrame(const MapFrameSpec &spec) : impl_(std::make_unique<Impl>()) {
    Impl &m = *impl_;
    m.ctx.reset(proj_context_create());
    if (!m.ctx) {
        throw std::runtime_error("cannot start PROJ (out of memory)");
    }
    PJ_CONTEXT *ctx = m.ctx.get();
    proj_log_level(ctx, PJ_LOG_NONE); // errors reach the user as exceptions, not on stderr

    PjPtr source(proj_create(ctx, "EPSG:4979")); // WGS 84 geographic 3D: the trajectory's frame
    if (!source) {
        throw std::runtime_error("PROJ does not know EPSG:4979 (WGS 84 3D): is its database proj.db installed?");
    }

    const std::string height = spec.height == "ellipsoidal" ? "" : spec.height;
    PjPtr horizontal;
    PjPtr given_vertical;
    if (!spec.crs.empty()) {
        PjPtr crs = create_crs(ctx, spec.crs, "--crs");
        horizontal = horizontal_part(ctx, crs.get());
        if (!horizontal || !is_projected(proj_get_type(horizontal.get()))) {
            throw std::runtime_error("--crs '" + spec.crs + "' (" + pj_name(crs.get()) +
                                     ") is not a projected CRS: give a map projection such as EPSG:32632 (UTM zone "
                                     "32N), or leave --crs out for latitude and longitude");
        }
        check_axes(ctx, horizontal.get(), spec.crs);
        if (proj_get_type(crs.get()) == PJ_TYPE_COMPOUND_CRS) {
            if (!height.empty()) {
                throw std::runtime_error("--crs '" + spec.crs + "' has heights of its own: leave --height out");
            }
            given_vertical.reset(proj_crs_get_sub_crs(ctx, crs.get(), 1));
        }
        m.projected = true;
    } else {
        horizontal.reset(proj_create(ctx, "EPSG:4326"));
    }

    PjPtr vertical;
    if (given_vertical) {
        vertical = std::move(given_vertical);
    } else if (height == "egm96") {
        vertical.reset(proj_create(ctx, "EPSG:5773")); // EGM96 height
    } else if (!height.empty()) {
        vertical = create_crs(ctx, height, "--height");
        if (proj_get_type(vertical.get()) != PJ_TYPE_VERTICAL_CRS) {
            throw std::runtime_error("--height '" + height + "' (" + pj_name(vertical.get()) +
                                     ") is not a vertical CRS: use ellipsoidal, egm96 or a vertical CRS such as "
                                     "EPSG:5773");
        }
    }

    if (vertical) {
        m.changes_height = true;
        const std::string name = pj_name(horizontal.get()) + " + " + pj_name(vertical.get());
        m.target.reset(proj_create_compound_crs(ctx, name.c_str(), horizontal.get(), vertical.get()));
    } else if (m.projected) {
        m.target.reset(proj_crs_promote_to_3D(ctx, nullptr, horizontal.get()));
    } else {
        m.target.reset(proj_clone(ctx, source.get()));
    }
    if (!m.target) {
        throw std::runtime_error("PROJ cannot combine '" + spec.crs + "' with heights '" + spec.height + "'");
    }
    if (m.projected) {
        // The map projection alone (the CRS's conversion from its base geographic CRS), with
        // (lon deg, lat deg) in and (easting, northing) out, and its ellipsoid, for the
        // convergence and the scale factor.
        PjPtr conversion(proj_crs_get_coordoperation(ctx, horizontal.get()));
        PjPtr ellipsoid(proj_get_ellipsoid(ctx, horizontal.get()));
        int computed_inverse = 0;
        if (!conversion || !ellipsoid ||
            proj_ellipsoid_get_parameters(ctx, ellipsoid.get(), &m.a_m, nullptr, &computed_inverse, &m.inv_f) == 0) {
            throw std::runtime_error("PROJ gives no map projection and ellipsoid for --crs '" + spec.crs + "'");
        }
        m.projection.reset(proj_normalize_for_visualization(ctx, conversion.get()));
        if (!m.projection) {
            throw std::runtime_error("PROJ cannot order the axes of " + pj_name(horizontal.get()) + " as east, north");
        }
    }

    // The most accurate operation whose grids are installed.
    const ListPtr ops =
        operations(ctx, source.get(), m.target.get(), PROJ_GRID_AVAILABILITY_DISCARD_OPERATION_IF_MISSING_GRID);
    if (!ops || proj_list_get_count(ops.get()) == 0) {
        const std::vector<std::string> grids = missing_grids(ctx, source.get(), m.target.get());
        if (!grids.empty()) {
            std::string list;
            for (const std::string &g : grids) {
                list += (list.empty() ? "" : ", ") + g;
            }
            throw std::runtime_error("the transformation to " + pj_name(m.target.get()) + " needs the grid file " +
                                     list + ", which is not installed (PROJ searches its data folder and PROJ_DATA)");
        }
        throw std::runtime_error("PROJ knows no transformation from WGS 84 to " + pj_name(m.target.get()));
    }
    PjPtr best(proj_list_get(ctx, ops.get(), 0));
    m.operation.reset(proj_normalize_for_visualization(ctx, best.get()));
    if (!m.operation) {
        throw std::runtime_error("PROJ cannot order the axes of " + pj_name(m.target.get()) + " as east, north");
    }
}

MapFrame::~MapFrame() = default;
MapFrame::MapFrame(MapFrame &&) noexcept = default;
MapFrame &MapFrame::operator=(MapFrame &&) noexcept = default;

bool MapFrame::projected() const { return impl_->projected; }

bool MapFrame::changes_height() const { return impl_->changes_height; }

MapPoint MapFrame::to_map(const nav::Geodetic &pos) const {
    const Impl &m = *impl_;
    const double lat_deg = pos.lat_rad * kRadToDeg;
    const double lon_deg = pos.lon_rad * kRadToDeg;
    proj_errno_reset(m.operation.get());
    const PJ_COORD out = proj_trans(m.operation.get(), PJ_FWD, proj_coord(lon_deg, lat_deg, pos.h_m, HUGE_VAL));
    const int err = proj_errno(m.operation.get());
    if (err != 0 || !std::isfinite(out.xyz.x) || !std::isfinite(out.xyz.y) || !std::isfinite(out.xyz.z)) {
        char where[96];
        std::snprintf(where, sizeof where, "lat %.6f, lon %.6f deg", lat_deg, lon_deg);
        const char *why = err != 0 ? proj_context_errno_string(m.ctx.get(), err) : "no finite result";
        throw std::runtime_error(std::string("PROJ cannot transform ") + where + " to " + pj_name(m.target.get()) +
                                 ": " + (why != nullptr ? why : "unknown error"));
    }
    MapPoint p;
    p.height_m = out.xyz.z;
    if (!m.projected) {
        return p;
    }
    p.easting_m = out.xyz.x;
    p.northing_m = out.xyz.y;
    // Convergence and scale from the partial derivatives of the projection (central
    // differences over 1e-6 rad, 6 m: truncation ~1e-12, rounding ~1e-10 relative):
    //   true north (d phi) lies at grid bearing atan2(dE/dphi, dN/dphi) = -gamma,
    //   k = |d(E, N)/d phi| / M, the scale along the meridian, M the meridian radius of
    //   curvature of the projection's ellipsoid (Snyder 1987, eq. 4-18; Groves 2013 eq. 2.105);
    //   defined at the poles too, where the parallel's is not.
    constexpr double kStep = 1e-6;
    const auto grid = [&](double dlon, double dlat) {
        const PJ_COORD c =
            proj_trans(m.projection.get(), PJ_FWD,
                       proj_coord((pos.lon_rad + dlon) * kRadToDeg, (pos.lat_rad + dlat) * kRadToDeg, 0, 0));
        return Eigen::Vector2d(c.xy.x, c.xy.y);
    };
    const Eigen::Vector2d d_dlat = (grid(0.0, kStep) - grid(0.0, -kStep)) / (2.0 * kStep);
    if (!d_dlat.allFinite()) {
        throw std::runtime_error("PROJ cannot compute the scale and convergence of " + pj_name(m.target.get()) +
                                 " at the point");
    }
    const double f = m.inv_f != 0.0 ? 1.0 / m.inv_f : 0.0;
    const double e2 = f * (2.0 - f);
    const double sin_lat = std::sin(pos.lat_rad);
    const double M = m.a_m * (1.0 - e2) / std::pow(1.0 - e2 * sin_lat * sin_lat, 1.5);
    p.convergence_rad = -std::atan2(d_dlat.x(), d_dlat.y());
    p.scale_factor = d_dlat.norm() / M;
    return p;
}

std::string MapFrame::name() const { return pj_name(impl_->target.get()); }

std::string MapFrame::prj_wkt() const {
    PJ_CONTEXT *ctx = impl_->ctx.get();
    const char *esri = proj_as_wkt(ctx, impl_->target.get(), PJ_WKT1_ESRI, nullptr);
    if (esri != nullptr) {
        return esri;
    }
    const char *wkt2 = proj_as_wkt(ctx, impl_->target.get(), PJ_WKT2_2019, nullptr);
    return wkt2 != nullptr ? wkt2 : "";
}

Eigen::Matrix3d enu_to_grid(double convergence_rad) {
    const double c = std::cos(convergence_rad), s = std::sin(convergence_rad);
    Eigen::Matrix3d R;
    R << c, -s, 0.0, //
        s, c, 0.0,   //
        0.0, 0.0, 1.0;
    return R;
}

} // namespace geotraj::client
