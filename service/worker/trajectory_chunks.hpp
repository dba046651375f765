// A stored trajectory as geotraj.trajectory_t chunks that each fit one UDP datagram.
#pragma once

#include "storage/solution.hpp"

#include <geotraj/trajectory_t.hpp>

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace geotraj::worker {

// Epochs per chunk so that a chunk published on `channel` (LCM header, channel name and
// message) stays within max_datagram_bytes; throws std::invalid_argument when not even one fits.
int epochs_per_chunk(const std::string &mission, const std::string &channel, int max_datagram_bytes);

// The number of chunks of `epochs` epochs, and chunk `index` of `count` holding chunk_epochs
// (degrees for angles, as the message says): a publisher makes each just before it sends it.
int chunk_count(std::int64_t epochs, int epochs_per_chunk);
geotraj::trajectory_t trajectory_chunk(const std::string &mission, int64_t solution_id,
                                       std::span<const storage::TrajectoryEpochRow> chunk_epochs, int index, int count);

// All the chunks in order.
std::vector<geotraj::trajectory_t> trajectory_chunks(const std::string &mission, int64_t solution_id,
                                                     const std::vector<storage::TrajectoryEpochRow> &epochs,
                                                     int epochs_per_chunk);

// Bytes of the datagram LCM 1.3.1 sends for a message of `encoded_size` on `channel`.
inline int datagram_bytes(const std::string &channel, int encoded_size) {
    return 8 + static_cast<int>(channel.size()) + 1 + encoded_size; // magic, sequence, channel, NUL
}

} // namespace geotraj::worker
