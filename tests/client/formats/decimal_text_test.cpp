// append_fixed and append_general write what printf writes, byte for byte: on values of every
// magnitude a trajectory row holds and beyond, on the values next to a rounding tie (where a
// scaled product's own rounding could tip the last digit) and next to the powers of ten (where
// "%g" changes its number of decimals).
#include "client/formats/decimal_text.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace geotraj::client {
namespace {

std::string printf_text(const char *format, int precision, double v) {
    char buf[512];
    const int n = std::snprintf(buf, sizeof buf, format, precision, v);
    return std::string(buf, static_cast<std::size_t>(n));
}

std::string fixed_text(double v, int decimals) {
    char buf[512];
    const char *end = append_fixed(buf, buf + sizeof buf, v, decimals);
    return end == nullptr ? "<no room>" : std::string(static_cast<const char *>(buf), end);
}

std::string general_text(double v, int digits) {
    char buf[512];
    const char *end = append_general(buf, buf + sizeof buf, v, digits);
    return end == nullptr ? "<no room>" : std::string(static_cast<const char *>(buf), end);
}

// The first few values whose text differs from printf's (an empty list when none does).
struct Mismatches {
    std::vector<std::string> shown;
    long count = 0;
    void check(double v, int precision, bool general) {
        const std::string want = printf_text(general ? "%.*g" : "%.*f", precision, v);
        const std::string got = general ? general_text(v, precision) : fixed_text(v, precision);
        if (got != want) {
            ++count;
            if (shown.size() < 10) {
                char value[64];
                std::snprintf(value, sizeof value, "%.17g", v);
                shown.push_back(std::string(general ? "%g" : "%f") + " precision " + std::to_string(precision) +
                                " of " + value + ": " + got + " instead of " + want);
            }
        }
    }
};

void expect_none(const Mismatches &m, long checked) {
    std::string list;
    for (const std::string &s : m.shown) {
        list += "\n  " + s;
    }
    EXPECT_EQ(m.count, 0) << "of " << checked << " values:" << list;
}

TEST(DecimalText, RandomValuesOfEveryMagnitudeAsPrintf) {
    std::mt19937_64 rng(20261221);
    std::uniform_real_distribution<double> exponent(-14.0, 17.0);
    std::uniform_int_distribution<int> decimals(0, 22), digits(0, 17);
    Mismatches m;
    long checked = 0;
    for (int i = 0; i < 300000; ++i) {
        const double v = ((i & 1) != 0 ? -1.0 : 1.0) * std::pow(10.0, exponent(rng));
        m.check(v, decimals(rng), false);
        m.check(v, digits(rng), true);
        checked += 2;
    }
    expect_none(m, checked);
}

TEST(DecimalText, ValuesNextToARoundingTieAsPrintf) {
    // (k + 1/2) 10^-d and the doubles either side: the exact value is a tie, or a hair off one
    std::mt19937_64 rng(7);
    std::uniform_int_distribution<long> whole(0, 99999999);
    Mismatches m;
    long checked = 0;
    for (int d = 0; d <= 12; ++d) {
        for (int i = 0; i < 4000; ++i) {
            const double tie = (static_cast<double>(whole(rng)) + 0.5) / std::pow(10.0, d);
            for (const double v : {tie, std::nextafter(tie, 0.0), std::nextafter(tie, 1e300), -tie}) {
                m.check(v, d, false);
                // the same digits as significant ones: the tie in "%g"'s last digit
                const int digits = std::max(1, static_cast<int>(std::floor(std::log10(std::fabs(v)))) + 1 + d);
                m.check(v, digits, true);
                checked += 2;
            }
        }
    }
    expect_none(m, checked);
}

TEST(DecimalText, PowersOfTenAndTheirNeighboursAsPrintf) {
    Mismatches m;
    long checked = 0;
    for (int e = -8; e <= 18; ++e) {
        const double p = std::pow(10.0, e);
        for (const double base : {p, 9.9999995 * p / 10.0, 9.999995 * p / 10.0, 9.5 * p / 10.0}) {
            double v = base;
            for (int step = 0; step < 4; ++step) {
                v = std::nextafter(v, 0.0);
            }
            for (int step = 0; step < 9; ++step, v = std::nextafter(v, 1e300)) {
                for (int precision = 0; precision <= 16; ++precision) {
                    m.check(v, precision, false);
                    m.check(v, precision, true);
                    m.check(-v, precision, true);
                    checked += 3;
                }
            }
        }
    }
    expect_none(m, checked);
}

TEST(DecimalText, ZerosSignsNonFiniteValuesAndNegativePrecisionsAsPrintf) {
    Mismatches m;
    const double inf = std::numeric_limits<double>::infinity();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const std::vector<double> values = {0.0,   -0.0,      -1e-9,  1e-9,     -0.0049, 0.0051,       5e-324, -5e-324,
                                        1e300, -1e300,    inf,    -inf,     0.5,     1.5,          2.5,    -2.5,
                                        1e15,  9.0072e15, 1.2e17, 123456.5, nan,     0.00123456789};
    // a negative precision is taken as omitted (6)
    for (const double v : values) {
        for (int precision = -2; precision <= 8; ++precision) {
            m.check(v, precision, false);
            m.check(v, precision, true);
        }
    }
    expect_none(m, static_cast<long>(values.size()) * 22);
}

TEST(DecimalText, NoRoomIsNullNotAnOverrun) {
    char buf[8] = {'x', 'x', 'x', 'x', 'x', 'x', 'x', 'x'};
    EXPECT_EQ(append_fixed(buf, buf + 4, 123.456, 3), nullptr); // "123.456" needs 7
    EXPECT_EQ(append_general(buf, buf + 4, 0.000123456, 6), nullptr);
    EXPECT_EQ(buf[4], 'x');
    const char *end = append_fixed(buf, buf + 7, 123.456, 3);
    ASSERT_NE(end, nullptr);
    EXPECT_EQ(std::string(static_cast<const char *>(buf), end), "123.456");
}

} // namespace
} // namespace geotraj::client
