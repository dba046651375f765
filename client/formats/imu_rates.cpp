#include "client/formats/imu_rates.hpp"

namespace geotraj::client {

std::vector<nav::ImuSample> increments_from_rates(const std::vector<RateSample> &rates) {
    std::vector<nav::ImuSample> out;
    out.reserve(rates.size());
    for (std::size_t k = 1; k < rates.size(); ++k) {
        const RateSample &a = rates[k - 1], &b = rates[k];
        nav::ImuSample s;
        s.utime = b.utime;
        s.dt_s = b.dt_s;
        if (b.after_gap) { // the sample before is too far to interpolate from
            s.dtheta_b = b.w_s * b.dt_s;
            s.dvel_b = b.f_s * b.dt_s;
        } else { // trapezoid
            s.dtheta_b = 0.5 * (a.w_s + b.w_s) * b.dt_s;
            s.dvel_b = 0.5 * (a.f_s + b.f_s) * b.dt_s;
        }
        out.push_back(s);
    }
    return out;
}

} // namespace geotraj::client
