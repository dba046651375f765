// The WGS84 earth model against GeographicLib, an independent implementation.
#include "service/nav/earth.hpp"
#include "service/nav/wgs84.hpp"

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/NormalGravity.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {

using geotraj::nav::Geodetic;
constexpr double kDeg = std::numbers::pi / 180.0;

TEST(Earth, RadiiMatchGeographicLib) {
    // GeographicLib gives the radii of curvature through the ellipsoid's meridional and
    // transverse radii; here we use its Geocentric class's derivative of the local frame:
    // M = (dX/dlat)/(1 rad) along the meridian at h = 0, N = p / cos(lat).
    const GeographicLib::Geocentric &g = GeographicLib::Geocentric::WGS84();
    for (double lat_deg = -89.0; lat_deg <= 89.0; lat_deg += 0.5) {
        double X, Y, Z;
        g.Forward(lat_deg, 0.0, 0.0, X, Y, Z);
        const double N_ref = X / std::cos(lat_deg * kDeg);
        // meridian radius from the curvature of the meridian ellipse: M = (a b)^2 / (a^2 cos^2 + b^2 sin^2)^(3/2)
        const double a = g.EquatorialRadius(), b = a * (1.0 - g.Flattening());
        const double c = std::cos(lat_deg * kDeg), s = std::sin(lat_deg * kDeg);
        const double M_ref = (a * b) * (a * b) / std::pow(a * a * c * c + b * b * s * s, 1.5);
        const auto r = geotraj::nav::radii(lat_deg * kDeg);
        EXPECT_NEAR(r.N_m / N_ref - 1.0, 0.0, 1e-9) << "lat " << lat_deg;
        EXPECT_NEAR(r.M_m / M_ref - 1.0, 0.0, 1e-9) << "lat " << lat_deg;
    }
}

TEST(Earth, GeodeticToEcefAndBackMatchGeographicLib) {
    const GeographicLib::Geocentric &g = GeographicLib::Geocentric::WGS84();
    for (double lat_deg = -89.0; lat_deg <= 89.0; lat_deg += 7.3) {
        for (double lon_deg = -180.0; lon_deg < 180.0; lon_deg += 23.7) {
            for (double h : {-500.0, 0.0, 2000.0, 12000.0}) {
                double X, Y, Z;
                g.Forward(lat_deg, lon_deg, h, X, Y, Z);
                const Eigen::Vector3d x = geotraj::nav::geodetic_to_ecef({lat_deg * kDeg, lon_deg * kDeg, h});
                const double rel = (x - Eigen::Vector3d(X, Y, Z)).norm() / Eigen::Vector3d(X, Y, Z).norm();
                EXPECT_LT(rel, 1e-9) << lat_deg << " " << lon_deg << " " << h;

                double lat_r, lon_r, h_r;
                g.Reverse(X, Y, Z, lat_r, lon_r, h_r);
                const Geodetic back = geotraj::nav::ecef_to_geodetic(Eigen::Vector3d(X, Y, Z));
                EXPECT_NEAR(back.lat_rad, lat_r * kDeg, 1e-12);
                EXPECT_NEAR(std::remainder(back.lon_rad - lon_r * kDeg, 2 * std::numbers::pi), 0.0, 1e-12);
                EXPECT_NEAR(back.h_m, h_r, 1e-6);
            }
        }
    }
}

TEST(Earth, NormalGravityMatchesGeographicLib) {
    const GeographicLib::NormalGravity &ng = GeographicLib::NormalGravity::WGS84();
    double worst = 0.0;
    for (double lat_deg = -89.0; lat_deg <= 89.0; lat_deg += 1.0) {
        for (double h = -500.0; h <= 12000.0; h += 500.0) {
            double gy, gz; // northerly and up components, m/s^2 (Gravity returns the potential)
            ng.Gravity(lat_deg, h, gy, gz);
            const double gamma_ref = std::hypot(gy, gz);
            const double gamma = geotraj::nav::normal_gravity(lat_deg * kDeg, h);
            worst = std::max(worst, std::abs(gamma - gamma_ref));
            EXPECT_NEAR(gamma, gamma_ref, 1e-6) << "lat " << lat_deg << " h " << h;
        }
    }
    std::printf("normal gravity: max |geotraj - GeographicLib| = %.3g m/s^2\n", worst);
}

TEST(Earth, NedToEcefRotationMatchesGeographicLib) {
    const GeographicLib::Geocentric &g = GeographicLib::Geocentric::WGS84();
    for (double lat_deg : {-89.0, -33.87, 0.0, 48.78, 89.0}) {
        for (double lon_deg : {-170.0, 0.0, 9.18, 151.21}) {
            double X, Y, Z;
            std::vector<double> M(9); // ENU -> ECEF, row-major
            g.Forward(lat_deg, lon_deg, 0.0, X, Y, Z, M);
            const Eigen::Matrix3d C = geotraj::nav::C_ne(lat_deg * kDeg, lon_deg * kDeg);
            for (int r = 0; r < 3; ++r) {
                // NED columns: N = ENU col 1, E = ENU col 0, D = -ENU col 2
                EXPECT_NEAR(C(r, 0), M[3 * r + 1], 1e-12);
                EXPECT_NEAR(C(r, 1), M[3 * r + 0], 1e-12);
                EXPECT_NEAR(C(r, 2), -M[3 * r + 2], 1e-12);
            }
        }
    }
}

TEST(Earth, EarthAndTransportRates) {
    const double lat = 48.0 * kDeg;
    const Eigen::Vector3d w = geotraj::nav::earth_rate_n(lat);
    EXPECT_NEAR(w.norm(), geotraj::nav::wgs84::kOmegaIe, 1e-18);
    // earth rate is the ECEF z axis seen from n: C_ne * w_n = (0, 0, w_ie)
    const Eigen::Vector3d w_e = geotraj::nav::C_ne(lat, 0.3) * w;
    EXPECT_NEAR(w_e.x(), 0.0, 1e-18);
    EXPECT_NEAR(w_e.y(), 0.0, 1e-18);
    EXPECT_NEAR(w_e.z(), geotraj::nav::wgs84::kOmegaIe, 1e-18);

    // Transport rate: flying north at v, lat changes at v/(M+h): w_en_E = -dlat/dt.
    const double h = 2000.0, v = 70.0;
    const auto r = geotraj::nav::radii(lat);
    const Eigen::Vector3d wn = geotraj::nav::transport_rate_n(lat, h, Eigen::Vector3d(v, 0, 0));
    EXPECT_NEAR(wn.y(), -v / (r.M_m + h), 1e-18);
    // Flying east: w_en = dlon/dt (cos lat, 0, -sin lat).
    const Eigen::Vector3d we = geotraj::nav::transport_rate_n(lat, h, Eigen::Vector3d(0, v, 0));
    const double dlon = v / ((r.N_m + h) * std::cos(lat));
    EXPECT_NEAR(we.x(), dlon * std::cos(lat), 1e-18);
    EXPECT_NEAR(we.z(), -dlon * std::sin(lat), 1e-18);
}

} // namespace
