#include "client/formats/decimal_text.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <system_error>

namespace geotraj::client {

namespace {

// 10^0 .. 10^22: every one exact in binary64 (5^22 < 2^53).
constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                             1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
constexpr int kMaxPow10 = 22;
// Below 2^53 every integer is a double, and floor(y) and y - floor(y) are exact.
constexpr double kExactIntegers = 9007199254740992.0;
// The most significant digits the fast path of append_general takes: n < 10^(p+1) <= 2^53.
constexpr int kMaxGeneralDigits = 15;

char *to_chars_or_null(char *first, char *last, double v, std::chars_format f, int precision) {
    const auto r = std::to_chars(first, last, v, f, precision);
    return r.ec == std::errc() ? r.ptr : nullptr;
}

// |v| 10^decimals rounded to the nearest integer as the exact product would be, when the
// product's rounding cannot have changed that (decimal_text.hpp); false otherwise.
bool scaled_integer(double v, int decimals, uint64_t &n) {
    if (decimals < 0 || decimals > kMaxPow10 || !std::isfinite(v)) {
        return false;
    }
    // y = |v| 10^d rounded once: |y - exact| <= ulp(y) / 2 <= 2^-53 y (IEEE 754 multiplication)
    const double y = std::fabs(v) * kPow10[decimals];
    if (!(y < kExactIntegers)) {
        return false;
    }
    const double whole = std::floor(y);
    const double fraction = y - whole; // exact (Sterbenz's lemma for y >= 1; y itself below)
    // the exact product rounds as y does unless an integer + 1/2 lies between them
    if (std::fabs(fraction - 0.5) <= y * 0x1p-51) {
        return false;
    }
    n = static_cast<uint64_t>(whole) + (fraction > 0.5 ? 1 : 0);
    return true;
}

// "-" when negative, then n with a point before its last `decimals` digits (zeros in front as
// needed, one before the point at least).
char *put_scaled(char *first, char *last, bool negative, uint64_t n, int decimals) {
    char digits[24];
    const auto r = std::to_chars(digits, digits + sizeof digits, n);
    const int count = static_cast<int>(r.ptr - digits);
    // below 1: "0.", the zeros that the digits do not fill, the digits
    const int zeros = count > decimals ? 0 : decimals - count;
    const int whole = count > decimals ? count - decimals : 1;
    const int length = (negative ? 1 : 0) + whole + (decimals > 0 ? 1 + decimals : 0);
    if (last - first < length) {
        return nullptr;
    }
    char *out = first;
    if (negative) {
        *out++ = '-';
    }
    if (count > decimals) {
        out = std::copy_n(digits, whole, out);
        if (decimals > 0) {
            *out++ = '.';
            out = std::copy_n(digits + whole, decimals, out);
        }
        return out;
    }
    *out++ = '0';
    if (decimals > 0) {
        *out++ = '.';
        out = std::fill_n(out, zeros, '0');
        out = std::copy_n(digits, count, out);
    }
    return out;
}

} // namespace

char *append_fixed(char *first, char *last, double v, int decimals) {
    uint64_t n = 0;
    if (!scaled_integer(v, decimals, n)) {
        return to_chars_or_null(first, last, v, std::chars_format::fixed, decimals);
    }
    // printf writes the sign of a negative value that rounds to zero too ("-0.000")
    return put_scaled(first, last, std::signbit(v), n, decimals);
}

char *append_general(char *first, char *last, double v, int digits) {
    // "%.*g" (C11 7.21.6.1): with X the decimal exponent of v rounded to P significant digits,
    // "%.(P-1-X)f" when P > X >= -4, then trailing zeros and a trailing point dropped. The fast
    // path takes 1e-4 <= |v| < 10^(P-1): there X0 = floor(log10 |v|) is X, or X - 1 when the
    // rounding carries into the next power, and then "%.(P-1-X0)f" is the same text with one
    // more trailing zero.
    const int p = std::max(digits, 1); // a precision of 0 is taken as 1, a negative one as omitted (6)
    const double a = std::fabs(v);
    if (digits < 0 || p > kMaxGeneralDigits || !(a >= 1e-4 && a < kPow10[p - 1])) {
        return to_chars_or_null(first, last, v, std::chars_format::general, digits);
    }
    int x0 = -4;
    while (x0 + 1 < p - 1 && a >= (x0 + 1 >= 0 ? kPow10[x0 + 1] : 1.0 / kPow10[-(x0 + 1)])) {
        ++x0;
    }
    const int decimals = p - 1 - x0;
    uint64_t n = 0;
    // n must have p digits (p + 1 when the rounding carried): else x0 was taken on the wrong side
    // of a power of ten that binary does not hold exactly
    if (!scaled_integer(v, decimals, n) || n < static_cast<uint64_t>(kPow10[p - 1]) ||
        n > static_cast<uint64_t>(kPow10[p])) {
        return to_chars_or_null(first, last, v, std::chars_format::general, digits);
    }
    char *end = put_scaled(first, last, std::signbit(v), n, decimals);
    if (end != nullptr && decimals > 0) {
        while (end[-1] == '0') {
            --end;
        }
        if (end[-1] == '.') {
            --end;
        }
    }
    return end;
}

} // namespace geotraj::client
