// The simulators' random numbers: std::mt19937_64 streams derived from one seed, with
// uniform and normal deviates computed here (not by <random>'s distributions, whose
// algorithms are implementation-defined), so a seed gives the same numbers with any
// standard library.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <random>

namespace geotraj::sim {

class SimRng {
public:
    // Stream `stream` of the seed: the engine is seeded through std::seed_seq from
    // (seed low 32 bits, seed high 32 bits, stream), so the streams of one seed are
    // independent and each one's draw order does not depend on the others.
    SimRng(uint64_t seed, uint32_t stream);

    // Uniform in [0, 1) with 53 random bits.
    double uniform();
    // Standard normal N(0, 1), Box-Muller (Box & Muller 1958): z0 = sqrt(-2 ln u1) cos(2 pi u2),
    // z1 = sqrt(-2 ln u1) sin(2 pi u2); the second value of each pair is kept for the next call.
    double normal();
    // Three independent standard normals, x then y then z.
    Eigen::Vector3d normal3();

private:
    std::mt19937_64 engine_;
    double spare_ = 0.0;
    bool has_spare_ = false;
};

} // namespace geotraj::sim
