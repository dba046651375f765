// A step of the error model's nominal for its tests (error_dynamics.hpp): a banked, climbing turn at 45 deg latitude.
#pragma once

#include "service/adjust/error_dynamics.hpp"

#include <Eigen/Geometry>

#include <cmath>

namespace geotraj::adjust::test {

inline NominalStep banked_climbing_step(double h_s) {
    NominalStep s;
    s.h_s = h_s;
    s.C_bn = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()) *
              Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()))
                 .toRotationMatrix();
    s.f_b = Eigen::Vector3d(0.4, -1.2, -10.1);
    s.f_n = s.C_bn * s.f_b;
    s.w_ib_b = Eigen::Vector3d(0.01, -0.02, 0.05);
    s.w_ie_n = 7.292115e-5 * Eigen::Vector3d(std::cos(M_PI / 4), 0.0, -std::sin(M_PI / 4));
    s.w_en_n = Eigen::Vector3d(1e-5, -2e-5, 1e-5);
    return s;
}

} // namespace geotraj::adjust::test
