#include "service/worker/trajectory_chunks.hpp"

#include <algorithm>
#include <numbers>
#include <stdexcept>

namespace geotraj::worker {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

geotraj::trajectory_t empty_chunk(const std::string &mission, int64_t solution_id) {
    geotraj::trajectory_t t;
    t.mission = mission;
    t.solution_id = solution_id;
    t.chunk_index = 0;
    t.chunk_count = 0;
    t.n = 0;
    return t;
}

void append(geotraj::trajectory_t &t, const storage::TrajectoryEpochRow &e) {
    t.utime.push_back(e.utime);
    t.lat_deg.push_back(e.lat_rad * kDeg);
    t.lon_deg.push_back(e.lon_rad * kDeg);
    t.height_m.push_back(e.h_m);
    std::vector<double> vel(3), rpy(3), sp(3), sv(3), sa(3);
    for (size_t k = 0; k < 3; ++k) {
        vel[k] = e.vel_ned_mps[k];
        rpy[k] = e.rpy_rad[k] * kDeg;
        sp[k] = e.std_pos_ned_m[k];
        sv[k] = e.std_vel_ned_mps[k];
        sa[k] = e.std_rpy_rad[k] * kDeg;
    }
    t.vel_ned.push_back(vel);
    t.rpy_deg.push_back(rpy);
    t.std_pos_ned_m.push_back(sp);
    t.std_vel_ned_mps.push_back(sv);
    t.std_rpy_deg.push_back(sa);
    ++t.n;
}

} // namespace

int epochs_per_chunk(const std::string &mission, const std::string &channel, int max_datagram_bytes) {
    geotraj::trajectory_t t = empty_chunk(mission, 0);
    const int base = datagram_bytes(channel, t.getEncodedSize());
    append(t, storage::TrajectoryEpochRow{});
    const int per_epoch = datagram_bytes(channel, t.getEncodedSize()) - base;
    const int n = (max_datagram_bytes - 1 - base) / per_epoch; // strictly under the limit
    if (n < 1) {
        throw std::invalid_argument("a trajectory chunk of mission '" + mission + "' on " + channel + " does not fit " +
                                    std::to_string(max_datagram_bytes) + " bytes");
    }
    return n;
}

int chunk_count(std::int64_t epochs, int per_chunk) { return static_cast<int>((epochs + per_chunk - 1) / per_chunk); }

geotraj::trajectory_t trajectory_chunk(const std::string &mission, int64_t solution_id,
                                       std::span<const storage::TrajectoryEpochRow> chunk_epochs, int index,
                                       int count) {
    geotraj::trajectory_t t = empty_chunk(mission, solution_id);
    t.chunk_index = index;
    t.chunk_count = count;
    for (const storage::TrajectoryEpochRow &e : chunk_epochs) {
        append(t, e);
    }
    return t;
}

std::vector<geotraj::trajectory_t> trajectory_chunks(const std::string &mission, int64_t solution_id,
                                                     const std::vector<storage::TrajectoryEpochRow> &epochs,
                                                     int per_chunk) {
    std::vector<geotraj::trajectory_t> chunks;
    const int n = chunk_count(static_cast<std::int64_t>(epochs.size()), per_chunk);
    const std::span<const storage::TrajectoryEpochRow> all(epochs);
    for (int i = 0; i < n; ++i) {
        const std::size_t begin = static_cast<std::size_t>(i) * static_cast<std::size_t>(per_chunk);
        chunks.push_back(trajectory_chunk(
            mission, solution_id, all.subspan(begin, std::min<std::size_t>(per_chunk, all.size() - begin)), i, n));
    }
    return chunks;
}

} // namespace geotraj::worker
