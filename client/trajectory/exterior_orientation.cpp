#include "client/trajectory/exterior_orientation.hpp"

#include "client/trajectory/map_frame.hpp"
#include "service/nav/lever_arm.hpp"

#include <algorithm>
#include <cmath>

namespace geotraj::client {

Eigen::Matrix3d opk_to_matrix(const OmegaPhiKappa &opk) {
    return (Eigen::AngleAxisd(opk.omega_rad, Eigen::Vector3d::UnitX()) *
            Eigen::AngleAxisd(opk.phi_rad, Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(opk.kappa_rad, Eigen::Vector3d::UnitZ()))
        .toRotationMatrix();
}

OmegaPhiKappa matrix_to_opk(const Eigen::Matrix3d &R) {
    // From the element matrix of R_x(omega) R_y(phi) R_z(kappa) (Kraus 2007); phi by
    // atan2 with the norm of the rest of the column, accurate also near +-90 deg.
    OmegaPhiKappa o;
    o.phi_rad = std::atan2(R(0, 2), std::hypot(R(1, 2), R(2, 2)));
    o.omega_rad = std::atan2(-R(1, 2), R(2, 2));
    o.kappa_rad = std::atan2(-R(0, 1), R(0, 0));
    return o;
}

Eigen::Matrix3d ned_to_enu() {
    Eigen::Matrix3d C;
    C << 0.0, 1.0, 0.0, //
        1.0, 0.0, 0.0,  //
        0.0, 0.0, -1.0;
    return C;
}

Eigen::Matrix3d image_to_mount() { return Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal(); }

ExteriorOrientation exterior_orientation(const nav::Geodetic &imu_pos, const Eigen::Quaterniond &q_bn,
                                         const SensorMount &mount) {
    ExteriorOrientation eo;
    const Eigen::Matrix3d C_bn_imu = q_bn.toRotationMatrix();
    eo.pos = nav::lever_arm_position(imu_pos, C_bn_imu, mount.lever_arm_b_m);
    // The body attitude against the NED frame at the sensor: C_b^{n_s} = C_e^{n_s} C_{n_imu}^e C_b^{n_imu}
    // (the two local frames differ by the lever arm over the earth radius, ~1e-7 rad per metre).
    const Eigen::Matrix3d C_bn =
        nav::C_ne(eo.pos.lat_rad, eo.pos.lon_rad).transpose() * nav::C_ne(imu_pos.lat_rad, imu_pos.lon_rad) * C_bn_imu;
    const Eigen::Matrix3d C_sn = C_bn * nav::euler_to_dcm(mount.boresight);
    eo.rpy = nav::dcm_to_euler(C_sn);
    eo.R_im = ned_to_enu() * C_sn * image_to_mount();
    eo.opk = matrix_to_opk(eo.R_im);
    return eo;
}

OmegaPhiKappa grid_opk(const ExteriorOrientation &eo, double convergence_rad) {
    return matrix_to_opk(enu_to_grid(convergence_rad) * eo.R_im);
}

Eigen::Vector3d opk_std_rad(const Eigen::Quaterniond &q_bn, const Eigen::Vector3d &std_rpy_rad,
                            const SensorMount &mount, double convergence_rad) {
    const Eigen::Matrix3d C_sb = nav::euler_to_dcm(mount.boresight);
    const Eigen::Matrix3d C_gn = enu_to_grid(convergence_rad) * ned_to_enu();
    const auto opk_of = [&](const nav::Euler &rpy) {
        const OmegaPhiKappa o = matrix_to_opk(C_gn * nav::euler_to_dcm(rpy) * C_sb * image_to_mount());
        return Eigen::Vector3d(o.omega_rad, o.phi_rad, o.kappa_rad);
    };
    const nav::Euler rpy = nav::quat_to_euler(q_bn);
    constexpr double kStep = 1e-6; // rad; the angles are smooth away from phi = +-90 deg
    Eigen::Matrix3d J;
    for (int k = 0; k < 3; ++k) {
        nav::Euler plus = rpy, minus = rpy;
        double *p = k == 0 ? &plus.roll_rad : k == 1 ? &plus.pitch_rad : &plus.yaw_rad;
        double *m = k == 0 ? &minus.roll_rad : k == 1 ? &minus.pitch_rad : &minus.yaw_rad;
        *p += kStep;
        *m -= kStep;
        Eigen::Vector3d d = opk_of(plus) - opk_of(minus);
        for (int i = 0; i < 3; ++i) {
            d[i] = nav::wrap_pi(d[i]); // kappa and omega may cross +-180 deg between the two
        }
        J.col(k) = d / (2.0 * kStep);
    }
    const Eigen::Matrix3d Sigma = J * std_rpy_rad.cwiseAbs2().asDiagonal() * J.transpose();
    return Sigma.diagonal().cwiseMax(0.0).cwiseSqrt();
}

} // namespace geotraj::client
