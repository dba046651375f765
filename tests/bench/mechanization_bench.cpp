// One strapdown mechanization step, and the lockstep advance of 22 copies (9 initial
// values + 12 bias/scale parameters + the nominal run: the numerical design matrix of the
// paper's §3.2). Targets: <= 250 ns per step, <= 80 ns per copy-step in lockstep.
#include "service/nav/attitude.hpp"
#include "service/nav/lockstep.hpp"
#include "service/nav/mechanization.hpp"

#include <benchmark/benchmark.h>

#include <vector>

namespace {

using namespace geotraj::nav;

NavState flight_state() {
    NavState x;
    x.pos = {0.85, 0.16, 1500.0};
    x.vel_n = {50.0, 48.0, -0.5};
    x.q_bn = euler_to_quat({0.2, 0.01, 0.8});
    return x;
}

ImuSample turn_sample(int i) {
    ImuSample s;
    s.utime = i * 5000;
    s.dt_s = 0.005;
    s.dtheta_b = {1e-4, 2e-5, 2.5e-4};
    s.dvel_b = {1e-4 * (i & 7), 0.01, -0.052};
    return s;
}

void BM_MechanizeStep(benchmark::State &state) {
    const auto scheme = static_cast<Scheme>(state.range(0));
    InsState ins = ins_start(flight_state());
    int i = 0;
    for (auto _ : state) {
        const ImuSample s = turn_sample(++i);
        mechanize(ins, s, scheme);
        benchmark::DoNotOptimize(ins);
    }
    state.SetItemsProcessed(state.iterations());
    state.SetLabel(scheme == Scheme::TwoSample ? "two-sample" : "paper eq. 5-6");
}
BENCHMARK(BM_MechanizeStep)->Arg(static_cast<int>(Scheme::TwoSample))->Arg(static_cast<int>(Scheme::PaperSimpson));

void BM_MechanizeLockstep22(benchmark::State &state) {
    constexpr int kCopies = 22;
    std::vector<ImuErrors> errors(kCopies);
    // As in the design matrix: the nominal run and the 9 initial-value perturbations share
    // the nominal sensor errors; each of the other 12 copies perturbs one bias or scale factor.
    for (int j = 0; j < 12; ++j) {
        set_imu_error_param(errors[10 + j], j, 1e-6);
    }
    const std::vector<NavState> initial(kCopies, flight_state());
    LockstepCopies copies(initial, errors);
    int i = 0;
    for (auto _ : state) {
        const ImuSample s = turn_sample(++i);
        copies.advance(s);
        benchmark::DoNotOptimize(copies);
    }
    // items = copy-steps, so items_per_second is copy-steps per second
    state.SetItemsProcessed(state.iterations() * kCopies);
}
BENCHMARK(BM_MechanizeLockstep22);

} // namespace

BENCHMARK_MAIN();
