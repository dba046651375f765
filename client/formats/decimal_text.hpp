// Numbers as decimal text, exactly as printf formats them in the C locale ("%.*f", "%.*g"), at
// a fraction of std::to_chars's cost for the values a trajectory row holds: a row of 19 numbers
// at 400 Hz is 27 million conversions an hour of flight.
//
// printf rounds the binary value itself to the nearest decimal of the precision asked (ties to
// even). The fast path scales by an exact power of ten and rounds the product; that product is
// within half an ulp of the exact one, so its rounding is the exact one's unless the fraction
// lies within that ulp of one half. Those values, and those whose scaled value is not below 2^53,
// go to std::to_chars (which the C++ standard specifies as printf).
#pragma once

namespace geotraj::client {

// Appends v with `decimals` digits after the point ("%.*f") at `first`; returns the end, or
// nullptr when [first, last) is too short.
char *append_fixed(char *first, char *last, double v, int decimals);

// Appends v with `digits` significant digits, trailing zeros dropped ("%.*g"); returns the end,
// or nullptr when [first, last) is too short.
char *append_general(char *first, char *last, double v, int digits);

} // namespace geotraj::client
