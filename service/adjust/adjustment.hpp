// The least-squares GPS/INS integration of Seifert & Kleusberg, with arcs: from raw IMU
// increments and DGPS positions to the trajectory with standard deviations.
//
//  1. input checks, IMU gaps bridged (input_check)
//  2. arcs (arcs) and initial values per arc (alignment)
//  3. Gauss-Newton iterations: a lockstep pass over the IMU data gives the numerical design
//     matrix and the normal equations (arc_pass), solved with their sparse
//     structure (normal_system); Levenberg-Marquardt damping when a step does not reduce
//     v^T P v; stop when every correction is below convergence_tolerance of its std. Before the
//     smoother, a step within design_reuse_std of where the design matrix was computed reuses
//     it, from a pass of the nominal copy alone (a chord step)
//  4. quality control: w-test of every DGPS epoch, rejection of outliers in rounds, each
//     followed by new iterations; a-posteriori sigma0 and the global test
//  5. the smoother (smoother.hpp) about the adjusted solution; with noise_model estimate, when
//     the estimate differs clearly from the settings the least-squares stage was weighed with,
//     steps 3-5 again with it (the first smoother stopping at that estimate)
//  6. an output pass, once, for the solution chosen: the trajectory at the output rate with its
//     standard deviations, epoch by epoch to a sink (trajectory_sink.hpp) or into the result
// This is the one code path of `geotraj adjust` and of the geotrajd worker.
#pragma once

#include "service/adjust/adjust_config.hpp"
#include "service/adjust/problem.hpp"
#include "service/adjust/result.hpp"
#include "service/adjust/trajectory_sink.hpp"

#include <cstddef>
#include <functional>
#include <string>

namespace geotraj::adjust {

// Called with a short description of each step ("iteration 3: v'Pv = ..."); may be empty.
using ProgressLog = std::function<void(const std::string &)>;

// Asked before each arc of every pass over the IMU data (the time a pass takes:
// tests/bench/adjust_bench.cpp prints it), possibly from several threads at once; returning
// true stops the run with adjust::Cancelled. A service uses it to abandon a job when it is asked to stop. May be empty.
using CancelCheck = std::function<bool()>;

// About how many epochs the output pass delivers for this input (at most one per IMU sample,
// or one per output interval): what a sink's storage may reserve.
std::size_t expected_trajectory_epochs(const AdjustInput &input, const AdjustConfig &config);

// Throws AdjustError for input the adjustment cannot use (the message says what and when),
// Cancelled when `cancelled` returned true. With a sink the trajectory goes to it as the
// output pass produces it (AdjustResult.trajectory stays empty; summary.trajectory_epochs
// counts them); what the sink throws is rethrown. The input is taken by value: a caller done
// with it moves it in, and a long flight's IMU samples are then held once, not twice.
AdjustResult run_adjustment(AdjustInput input, const AdjustConfig &config, const ProgressLog &log = {},
                            const CancelCheck &cancelled = {}, const TrajectorySink &sink = {});

} // namespace geotraj::adjust
