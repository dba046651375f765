// Outlier rejection in rounds: what the result reports as rejected agrees with the test the
// result itself reports (DgpsResidual::test_statistic, the prediction residual's T for a
// rejected epoch), also when the rounds run out.
#include "service/adjust/adjustment.hpp"
#include "service/adjust/statistics.hpp"
#include "tests/adjust/scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

namespace {

using namespace geotraj;

// A 10-minute survey flight with 1 % DGPS outliers of 1-5 m, the IMU's constant biases and
// scale factors solved for (the model fits the data, sigma0 ~ 1).
TEST(OutlierRejection, RoundLimitStillReacceptsEpochsThatFit) {
    sim::DgpsSimConfig dgps;
    dgps.outlier_fraction = 0.01;
    const test::Flight f = test::simulate_flight(test::survey_plan(600.0, 2), sim::imu_preset("bias-only"), dgps);
    ASSERT_GE(f.dgps.outliers.size(), 5u);

    adjust::AdjustConfig cfg;
    cfg.arc_length_s = 60.0;
    cfg.sensor_errors = nav::ImuErrorSet::BiasScale;
    // One rejection round: the first round also rejects good epochs next to outliers (their
    // statistics are inflated by the outlier still in the solution); once the outliers are out
    // their predictions fit again and the re-acceptance must take them back although no
    // further round is allowed.
    cfg.max_rejection_rounds = 1;
    const adjust::AdjustResult r = adjust::run_adjustment(f.input(), cfg);
    ASSERT_TRUE(r.summary.converged);
    ASSERT_EQ(r.residuals.size(), f.dgps.fixes.size());

    std::vector<char> is_outlier(f.dgps.fixes.size(), 0);
    for (const auto &o : f.dgps.outliers) {
        is_outlier[o.fix_index] = 1;
    }
    const double t_crit = adjust::chi2_quantile(1.0 - cfg.outlier_alpha, 3.0); // T ~ chi^2(3), no velocity
    int caught = 0, false_alarms = 0, rejected_but_fitting = 0;
    for (std::size_t j = 0; j < r.residuals.size(); ++j) {
        const adjust::DgpsResidual &res = r.residuals[j];
        ASSERT_EQ(res.utime, f.dgps.fixes[j].utime);
        if (!res.rejected) {
            continue;
        }
        (is_outlier[j] ? caught : false_alarms)++;
        if (res.test_statistic < t_crit) {
            ++rejected_but_fitting;
            std::printf("rejected although it fits: t = %.0f s, T = %.2f < %.2f\n",
                        static_cast<double>(res.utime - f.imu_config.t0_utime) * 1e-6, res.test_statistic, t_crit);
        }
    }
    const double good = static_cast<double>(f.dgps.fixes.size() - f.dgps.outliers.size());
    std::printf("%d of %zu outliers rejected, %d of %.0f good epochs rejected\n", caught, f.dgps.outliers.size(),
                false_alarms, good);
    EXPECT_EQ(rejected_but_fitting, 0);
    EXPECT_EQ(caught, static_cast<int>(f.dgps.outliers.size()));
    EXPECT_LE(false_alarms, 0.005 * good);
    EXPECT_EQ(r.summary.dgps_rejected, caught + false_alarms);
}

} // namespace
