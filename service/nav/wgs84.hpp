// WGS84 defining and derived constants (NIMA TR8350.2, 3rd ed., Tables 3.1-3.3).
#pragma once

namespace geotraj::nav::wgs84 {

inline constexpr double kA = 6378137.0;           // semi-major axis a, m
inline constexpr double kF = 1.0 / 298.257223563; // flattening f
inline constexpr double kOmegaIe = 7.292115e-5;   // earth rotation rate w_ie, rad/s
inline constexpr double kGM = 3.986004418e14;     // geocentric gravitational constant, m^3/s^2
inline constexpr double kB = kA * (1.0 - kF);     // semi-minor axis b, m
inline constexpr double kE2 = kF * (2.0 - kF);    // first eccentricity squared e^2
inline constexpr double kGammaE = 9.7803253359;   // normal gravity at the equator, m/s^2
inline constexpr double kGammaP = 9.8321849378;   // normal gravity at the poles, m/s^2
// Somigliana constant k = (b gamma_p - a gamma_e) / (a gamma_e)  (TR8350.2 eq. 4-1)
inline constexpr double kSomiglianaK = (kB * kGammaP - kA * kGammaE) / (kA * kGammaE);
// m = w^2 a^2 b / GM  (TR8350.2 eq. 4-3)
inline constexpr double kM = kOmegaIe * kOmegaIe * kA * kA * kB / kGM;

} // namespace geotraj::nav::wgs84
