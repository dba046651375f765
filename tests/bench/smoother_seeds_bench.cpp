// The smoother against the least-squares stage alone over several noise realizations of the
// engine tests' S2 flight (navigation-grade IMU, one hour, six lines, 1 Hz DGPS 5/8 cm): one
// flight says little about a figure that one weakly determined parameter drives (the heading,
// through the z-gyro scale factor over six turns), so this prints each seed and the mean.
// Run by hand (a few minutes): build/tests/bench/smoother_seeds_bench [seeds, default 8]
#include "service/adjust/adjustment.hpp"
#include "tests/adjust/scenario.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace {

using namespace geotraj;

test::Accuracy solve(const test::Flight &f, bool smoother) {
    adjust::AdjustConfig cfg;
    cfg.sensor_errors = nav::ImuErrorSet::BiasScale;
    cfg.noise_model = adjust::NoiseModelMode::Fixed; // the simulator's noise model, as set
    cfg.smoother = smoother;
    return test::accuracy(adjust::run_adjustment(f.input(), cfg), f, 5);
}

} // namespace

int main(int argc, char **argv) {
    const int seeds = argc > 1 ? std::atoi(argv[1]) : 8;
    std::printf("seed | least squares: pos RMS 3D m, yaw RMS deg, RMS(err/std) | smoother: the same\n");
    double sum[2][3] = {};
    for (int k = 0; k < seeds; ++k) {
        sim::ImuSimConfig imu = sim::imu_preset("navigation");
        imu.seed = 21 + 10 * static_cast<uint64_t>(k);
        sim::DgpsSimConfig dgps;
        dgps.seed = imu.seed + 1;
        const test::Flight f = test::simulate_flight(test::survey_plan(3600.0, 6), imu, dgps);
        const test::Accuracy a[2] = {solve(f, false), solve(f, true)};
        std::printf("%4d |", static_cast<int>(imu.seed));
        for (int m = 0; m < 2; ++m) {
            std::printf(" %.4f %.5f %.2f |", a[m].pos_rms_m, a[m].rpy_rms_deg.z(), a[m].normalized_rms);
            sum[m][0] += a[m].pos_rms_m;
            sum[m][1] += a[m].rpy_rms_deg.z();
            sum[m][2] += a[m].normalized_rms;
        }
        std::printf("\n");
        std::fflush(stdout);
    }
    std::printf("mean |");
    for (auto &m : sum) {
        std::printf(" %.4f %.5f %.2f |", m[0] / seeds, m[1] / seeds, m[2] / seeds);
    }
    std::printf("\n");
    return 0;
}
