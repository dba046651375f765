#include "service/nav/lockstep.hpp"

#include "service/nav/earth_terms.hpp"
#include "service/nav/wgs84.hpp"

#include <array>
#include <cmath>
#include <stdexcept>

namespace geotraj::nav {

namespace {

using Pack = LockstepCopies::Pack;
using Pack3 = LockstepCopies::Pack3;
using PackState = LockstepCopies::PackState;
using PackErrors = LockstepCopies::PackErrors;
using Chunk = LockstepCopies::Chunk;
constexpr int kLanes = 4;
// The helpers of a step are inlined into it, so that its packets stay in registers.

struct PackQuat {
    Pack w, x, y, z;
};

// Copies within these of copy 0 expand its earth terms (lockstep.hpp).
constexpr double kNearLatRad = 1e-5;
constexpr double kNearHeightM = 100.0;
// Below this squared angle a rotation vector's quaternion is its Taylor series (as
// rotvec_to_quat, attitude.cpp).
constexpr double kSeriesBelowRad2 = 1e-6;

[[gnu::always_inline]] inline Pack3 cross(const Pack3 &a, const Pack3 &b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// The Hamilton product a b (as Eigen's quaternion product).
[[gnu::always_inline]] inline PackQuat multiply(const PackQuat &a, const PackQuat &b) {
    return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
            a.w * b.y + a.y * b.w + a.z * b.x - a.x * b.z, a.w * b.z + a.z * b.w + a.x * b.y - a.y * b.x};
}

// The quaternion of rotation vector sign phi: (cos(a/2), sin(a/2)/a sign phi), a = |phi|
// (rotvec_to_quat, attitude.cpp: its Taylor series below kSeriesBelowRad2).
[[gnu::always_inline]] inline PackQuat rotation_quaternion(const Pack3 &phi, double sign) {
    const Pack a2 = phi.x.square() + phi.y.square() + phi.z.square();
    Pack c = 1.0 - a2 / 8.0 + a2.square() / 384.0;
    Pack s = 0.5 - a2 / 48.0 + a2.square() / 3840.0;
    if ((a2 >= kSeriesBelowRad2).any()) {
        for (int i = 0; i < kLanes; ++i) {
            if (a2[i] >= kSeriesBelowRad2) {
                const double a = std::sqrt(a2[i]);
                c[i] = std::cos(0.5 * a);
                s[i] = std::sin(0.5 * a) / a;
            }
        }
    }
    s *= sign;
    return {c, s * phi.x, s * phi.y, s * phi.z};
}

[[gnu::always_inline]] inline Pack3 broadcast(const Eigen::Vector3d &v) {
    return {Pack::Constant(v.x()), Pack::Constant(v.y()), Pack::Constant(v.z())};
}

// The raw sample less the copies' sensor errors (remove_imu_errors, imu_errors.cpp):
//   dvel = (dvel_raw - B0 dt) / (1 + kappa_A),
//   dtheta = (dtheta_raw - (D0 + c(a)) dt) / (1 + kappa_G),   a = dvel / dt.
[[gnu::always_inline]] inline void remove_errors(const ImuSample &raw, const PackErrors &e, Pack3 &dtheta_b,
                                                 Pack3 &dvel_b) {
    const double dt = raw.dt_s;
    const Pack3 u = broadcast(raw.dvel_b), th = broadcast(raw.dtheta_b);
    dvel_b = {(u.x - e.accel_bias_mps2.x * dt) / (1.0 + e.accel_scale.x),
              (u.y - e.accel_bias_mps2.y * dt) / (1.0 + e.accel_scale.y),
              (u.z - e.accel_bias_mps2.z * dt) / (1.0 + e.accel_scale.z)};
    Pack3 drift = e.gyro_bias_radps;
    if (e.has_g_sens) {
        // the regressors of eq. 17: (a1, a2, a3, a1 a3, a1 a2, a2 a3)
        const Pack a1 = dvel_b.x / dt, a2 = dvel_b.y / dt, a3 = dvel_b.z / dt;
        const std::array<Pack, 6> r = {a1, a2, a3, a1 * a3, a1 * a2, a2 * a3};
        const std::array<Pack *, 3> d = {&drift.x, &drift.y, &drift.z};
        for (std::size_t i = 0; i < 3; ++i) {
            Pack gr = e.gyro_g_sens[i][0] * r[0];
            for (std::size_t j = 1; j < 6; ++j) {
                gr += e.gyro_g_sens[i][j] * r[j];
            }
            *d[i] += gr;
        }
    }
    dtheta_b = {(th.x - drift.x * dt) / (1.0 + e.gyro_scale.x), (th.y - drift.y * dt) / (1.0 + e.gyro_scale.y),
                (th.z - drift.z * dt) / (1.0 + e.gyro_scale.z)};
}

// The earth terms a step uses at the copies' midpoints.
struct PackEarth {
    Pack sin_lat, cos_lat, M_plus_h, N_plus_h, gamma;
    Pack3 w_ie_n, w_en_n;
};

// Expanded about copy 0's (ref) to first order; lanes far from it evaluated on their own
// (lockstep.hpp).
[[gnu::always_inline]] inline PackEarth earth_terms_at(const EarthTerms &ref, const Pack &lat, const Pack &h,
                                                       const Pack3 &vel_n) {
    const Pack dlat = lat - ref.lat, dh = h - ref.h;
    PackEarth t;
    t.sin_lat = ref.sin_lat + ref.cos_lat * dlat;
    t.cos_lat = ref.cos_lat - ref.sin_lat * dlat;
    t.M_plus_h = ref.M_plus_h + ref.dM_dlat * dlat + dh;
    t.N_plus_h = ref.N_plus_h + ref.dN_dlat * dlat + dh;
    t.gamma = ref.gamma_n.z() + ref.dgamma_dlat * dlat + ref.dgamma_dh * dh;
    if ((dlat.abs() >= kNearLatRad || dh.abs() >= kNearHeightM).any()) {
        for (int i = 0; i < kLanes; ++i) {
            if (std::abs(dlat[i]) >= kNearLatRad || std::abs(dh[i]) >= kNearHeightM) {
                const EarthTerms own = earth_terms(lat[i], h[i], Eigen::Vector3d(vel_n.x[i], vel_n.y[i], vel_n.z[i]));
                t.sin_lat[i] = own.sin_lat;
                t.cos_lat[i] = own.cos_lat;
                t.M_plus_h[i] = own.M_plus_h;
                t.N_plus_h[i] = own.N_plus_h;
                t.gamma[i] = own.gamma_n.z();
            }
        }
    }
    // w_ie^n = w_ie (cos lat, 0, -sin lat) (Groves eq. 5.41)
    t.w_ie_n = {wgs84::kOmegaIe * t.cos_lat, Pack::Zero(), -wgs84::kOmegaIe * t.sin_lat};
    // w_en^n = (v_e/(N+h), -v_n/(M+h), -v_e tan lat/(N+h)) (Groves eq. 5.44)
    const Pack inv_Nh = 1.0 / t.N_plus_h;
    t.w_en_n = {vel_n.y * inv_Nh, -vel_n.x / t.M_plus_h, -vel_n.y * inv_Nh * t.sin_lat / t.cos_lat};
    return t;
}

// The midpoint of the coming interval, extrapolated from the last two states (Groves §5.5.3);
// on the very first sample the state itself.
struct Midpoint {
    Pack lat, h;
    Pack3 vel_n;
};

[[gnu::always_inline]] inline Midpoint midpoint(const Chunk &c, bool first) {
    if (first) {
        return {c.now.lat, c.now.h, c.now.vel_n};
    }
    const PackState &x = c.now, &p = c.prev;
    return {x.lat + 0.5 * (x.lat - p.lat),
            x.h + 0.5 * (x.h - p.h),
            {x.vel_n.x + 0.5 * (x.vel_n.x - p.vel_n.x), x.vel_n.y + 0.5 * (x.vel_n.y - p.vel_n.y),
             x.vel_n.z + 0.5 * (x.vel_n.z - p.vel_n.z)}};
}

// One two-sample step of four copies (mechanization.cpp: body_increment, step_two_sample,
// attitude_update), the same equations:
//   body: q_bb = q(dth + dth_(k-1) x dth / 12) (coning, Savage 1998 eq. 7.1.1.1-1; Titterton &
//     Weston eq. 11.27), v_total = u + 1/2 dth x u + 1/6 dth x (dth x u) + scul,
//     v_zeta = 1/2 u + 1/3 dth x u, scul = (dth_(k-1) x u + dvel_(k-1) x dth) / 12 (Savage 1998
//     eq. 7.2.2.2-13; Titterton & Weston eq. 11.38), u = dvel;
//   zeta = (w_ie + w_en) dt at the midpoint (Groves eq. 5.74);
//   v1 = v0 + C0 v_total - zeta x (C0 v_zeta) + (gamma - (2 w_ie + w_en) x v_mid) dt (eq. 2b);
//   q1 = q(-zeta) q0 q_bb, renormalized to first order (Groves eq. 5.73-5.76);
//   position by the trapezoid of the velocities (eq. 2a).
void step_chunk(Chunk &c, const ImuSample &raw, const EarthTerms &ref, bool first) {
    const double dt = raw.dt_s;
    Pack3 th, u;
    remove_errors(raw, c.errors, th, u);
    const Pack3 &pth = c.prev_dtheta_b, &pv = c.prev_dvel_b;

    // body increment
    const Pack3 w1 = cross(th, u);
    const Pack3 coning = cross(pth, th);
    const PackQuat q_bb =
        rotation_quaternion({th.x + coning.x / 12.0, th.y + coning.y / 12.0, th.z + coning.z / 12.0}, 1.0);
    const Pack3 thw1 = cross(th, w1), pthu = cross(pth, u), pvth = cross(pv, th);
    const Pack3 v_total = {u.x + 0.5 * w1.x + thw1.x / 6.0 + (pthu.x + pvth.x) / 12.0,
                           u.y + 0.5 * w1.y + thw1.y / 6.0 + (pthu.y + pvth.y) / 12.0,
                           u.z + 0.5 * w1.z + thw1.z / 6.0 + (pthu.z + pvth.z) / 12.0};
    const Pack3 v_zeta = {0.5 * u.x + w1.x / 3.0, 0.5 * u.y + w1.y / 3.0, 0.5 * u.z + w1.z / 3.0};

    // earth terms at the midpoint and the n-frame rotation
    const Midpoint mid = midpoint(c, first);
    const PackEarth e = earth_terms_at(ref, mid.lat, mid.h, mid.vel_n);
    const Pack3 zeta = {(e.w_ie_n.x + e.w_en_n.x) * dt, e.w_en_n.y * dt, (e.w_ie_n.z + e.w_en_n.z) * dt};

    // C0 = C_bn(k-1) from q_bn (as Eigen's toRotationMatrix)
    const PackState &x0 = c.now;
    const Pack tx = 2.0 * x0.qx, ty = 2.0 * x0.qy, tz = 2.0 * x0.qz;
    const Pack twx = tx * x0.qw, twy = ty * x0.qw, twz = tz * x0.qw;
    const Pack txx = tx * x0.qx, txy = ty * x0.qx, txz = tz * x0.qx;
    const Pack tyy = ty * x0.qy, tyz = tz * x0.qy, tzz = tz * x0.qz;
    const Pack C00 = 1.0 - (tyy + tzz), C01 = txy - twz, C02 = txz + twy;
    const Pack C10 = txy + twz, C11 = 1.0 - (txx + tzz), C12 = tyz - twx;
    const Pack C20 = txz - twy, C21 = tyz + twx, C22 = 1.0 - (txx + tyy);
    const Pack3 f = {C00 * v_total.x + C01 * v_total.y + C02 * v_total.z,
                     C10 * v_total.x + C11 * v_total.y + C12 * v_total.z,
                     C20 * v_total.x + C21 * v_total.y + C22 * v_total.z};
    const Pack3 g = {C00 * v_zeta.x + C01 * v_zeta.y + C02 * v_zeta.z, C10 * v_zeta.x + C11 * v_zeta.y + C12 * v_zeta.z,
                     C20 * v_zeta.x + C21 * v_zeta.y + C22 * v_zeta.z};
    const Pack3 zg = cross(zeta, g);
    const Pack3 rate = {2.0 * e.w_ie_n.x + e.w_en_n.x, e.w_en_n.y, 2.0 * e.w_ie_n.z + e.w_en_n.z};
    const Pack3 cor = cross(rate, mid.vel_n);

    PackState x1;
    x1.vel_n = {x0.vel_n.x + (f.x - zg.x) + (-cor.x) * dt, x0.vel_n.y + (f.y - zg.y) + (-cor.y) * dt,
                x0.vel_n.z + (f.z - zg.z) + (e.gamma - cor.z) * dt};
    const PackQuat q1 = multiply(multiply(rotation_quaternion(zeta, -1.0), {x0.qw, x0.qx, x0.qy, x0.qz}), q_bb);
    const Pack renorm = 0.5 * (3.0 - (q1.w.square() + q1.x.square() + q1.y.square() + q1.z.square()));
    x1.qw = q1.w * renorm;
    x1.qx = q1.x * renorm;
    x1.qy = q1.y * renorm;
    x1.qz = q1.z * renorm;
    x1.h = x0.h - 0.5 * (x0.vel_n.z + x1.vel_n.z) * dt;
    x1.lat = x0.lat + 0.5 * (x0.vel_n.x + x1.vel_n.x) * dt / e.M_plus_h;
    x1.lon = x0.lon + 0.5 * (x0.vel_n.y + x1.vel_n.y) * dt / (e.N_plus_h * e.cos_lat);

    c.prev = c.now;
    c.now = x1;
    c.prev_dtheta_b = th;
    c.prev_dvel_b = u;
}

void set_lane(Pack3 &p, int i, const Eigen::Vector3d &v) {
    p.x[i] = v.x();
    p.y[i] = v.y();
    p.z[i] = v.z();
}

} // namespace

LockstepCopies::LockstepCopies(std::span<const NavState> initial, std::span<const ImuErrors> errors, Scheme scheme)
    : size_(initial.size()), scheme_(scheme) {
    if (initial.empty() || initial.size() != errors.size()) {
        throw std::invalid_argument("LockstepCopies: one ImuErrors per initial state is required");
    }
    utime_ = prev_utime_ = initial[0].utime;
    if (scheme_ != Scheme::TwoSample) {
        errors_.assign(errors.begin(), errors.end());
        for (const NavState &x : initial) {
            single_.push_back(ins_start(x));
        }
        return;
    }
    chunks_.resize((size_ + kLanes - 1) / kLanes);
    for (std::size_t k = 0; k < chunks_.size() * kLanes; ++k) {
        const std::size_t from = k < size_ ? k : 0; // padding: copies of copy 0
        Chunk &c = chunks_[k / kLanes];
        const int i = static_cast<int>(k % kLanes);
        const NavState &x = initial[from];
        const Eigen::Quaterniond q = x.q_bn.normalized();
        c.now.lat[i] = x.pos.lat_rad;
        c.now.lon[i] = x.pos.lon_rad;
        c.now.h[i] = x.pos.h_m;
        set_lane(c.now.vel_n, i, x.vel_n);
        c.now.qw[i] = q.w();
        c.now.qx[i] = q.x();
        c.now.qy[i] = q.y();
        c.now.qz[i] = q.z();
        set_lane(c.prev_dtheta_b, i, Eigen::Vector3d::Zero());
        set_lane(c.prev_dvel_b, i, Eigen::Vector3d::Zero());
        const ImuErrors &e = errors[from];
        set_lane(c.errors.accel_bias_mps2, i, e.accel_bias_mps2);
        set_lane(c.errors.gyro_bias_radps, i, e.gyro_bias_radps);
        set_lane(c.errors.accel_scale, i, e.accel_scale);
        set_lane(c.errors.gyro_scale, i, e.gyro_scale);
        for (int r = 0; r < 3; ++r) {
            for (int m = 0; m < 6; ++m) {
                c.errors.gyro_g_sens[static_cast<std::size_t>(r)][static_cast<std::size_t>(m)][i] = e.gyro_g_sens(r, m);
            }
        }
        c.errors.has_g_sens = c.errors.has_g_sens || !e.gyro_g_sens.isZero(0.0);
    }
    for (Chunk &c : chunks_) {
        c.prev = c.now;
    }
}

void LockstepCopies::advance(const ImuSample &raw) {
    if (!(raw.dt_s > 0.0)) {
        throw std::invalid_argument("mechanize: IMU sample interval must be positive");
    }
    if (scheme_ != Scheme::TwoSample) {
        for (std::size_t k = 0; k < single_.size(); ++k) {
            mechanize(single_[k], raw, errors_[k], scheme_);
        }
    } else {
        // copy 0's earth terms at its midpoint, about which the copies expand theirs
        const Midpoint m = midpoint(chunks_[0], samples_ == 0);
        const EarthTerms ref = earth_terms(m.lat[0], m.h[0], Eigen::Vector3d(m.vel_n.x[0], m.vel_n.y[0], m.vel_n.z[0]));
        for (Chunk &c : chunks_) {
            step_chunk(c, raw, ref, samples_ == 0);
        }
    }
    prev_utime_ = utime_;
    utime_ = raw.utime;
    ++samples_;
}

NavState LockstepCopies::state(std::size_t k) const {
    return scheme_ != Scheme::TwoSample ? single_[k].nav : state_of(chunks_[k / kLanes].now, utime_, k);
}

NavState LockstepCopies::previous(std::size_t k) const {
    return scheme_ != Scheme::TwoSample ? single_[k].nav_prev : state_of(chunks_[k / kLanes].prev, prev_utime_, k);
}

NavState LockstepCopies::state_of(const PackState &x, int64_t utime, std::size_t k) const {
    const int i = static_cast<int>(k % kLanes);
    NavState s;
    s.utime = utime;
    s.pos = {x.lat[i], x.lon[i], x.h[i]};
    s.vel_n = {x.vel_n.x[i], x.vel_n.y[i], x.vel_n.z[i]};
    s.q_bn = Eigen::Quaterniond(x.qw[i], x.qx[i], x.qy[i], x.qz[i]);
    return s;
}

} // namespace geotraj::nav
