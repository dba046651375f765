// What the series check needs to know of a kind of sample: when two are the same measurement
// (a record sent twice), and the sampling interval a sample states itself (the IMU's dt).
#pragma once

#include "storage/samples.hpp"

#include <cstdint>

namespace geotraj::recorder {

// Every measured value and the time equal; the sequence number is not compared (a record sent
// twice is the same measurement whatever counter it carried).
bool same_measurement(const storage::ImuRow &a, const storage::ImuRow &b);
bool same_measurement(const storage::DgpsRow &a, const storage::DgpsRow &b);

// The interval the sample says it covers, µs, or 0 when the kind does not say (DGPS).
int64_t stated_interval_us(const storage::ImuRow &row);
int64_t stated_interval_us(const storage::DgpsRow &row);

} // namespace geotraj::recorder
