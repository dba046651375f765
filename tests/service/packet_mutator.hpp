// Mutations of valid LCM encodings for the fuzz tests of the recorder's channels: bytes
// flipped after the fingerprint, truncations, bytes appended, a string length or the
// num_settings count replaced by an edge value (0, -1, INT32_MIN, INT32_MAX, one off, beyond the
// packet), an aligned word overwritten, the fingerprint damaged. Deterministic for a seed.
#pragma once

#include <geotraj/dgps_t.hpp>
#include <geotraj/imu_t.hpp>
#include <geotraj/mission_t.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace geotraj::service_test {

// A valid encoding and where its int32 length and count fields are.
struct Encoding {
    std::vector<uint8_t> bytes;
    std::vector<size_t> string_lengths; // offsets of the strings' int32 lengths
    std::vector<size_t> counts;         // offsets of int32 element counts (num_settings)
};

template <class M> std::vector<uint8_t> encode(const M &m) {
    std::vector<uint8_t> bytes(static_cast<size_t>(m.getEncodedSize()));
    m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    return bytes;
}

inline size_t encoded_string(const std::string &s) { return 4 + s.size() + 1; }

// The layouts of lcmtypes/*.lcm: the 8-byte fingerprint, then the fields in order.
inline Encoding encoding(const geotraj::imu_t &m) { return {encode(m), {8 + 8 + 8}, {}}; }
inline Encoding encoding(const geotraj::dgps_t &m) { return {encode(m), {8 + 8 + 8}, {}}; }
inline Encoding encoding(const geotraj::mission_t &m) {
    Encoding e{encode(m), {}, {}};
    size_t at = 8 + 8;
    e.string_lengths.push_back(at);
    at += encoded_string(m.mission);
    e.string_lengths.push_back(at);
    at += encoded_string(m.source) + 1; // and the action
    e.counts.push_back(at);
    at += 4;
    for (const auto *list : {&m.setting_keys, &m.setting_values}) {
        for (const std::string &s : *list) {
            e.string_lengths.push_back(at);
            at += encoded_string(s);
        }
    }
    return e;
}

class PacketMutator {
public:
    static constexpr std::array<const char *, 7> kNames = {
        "bytes flipped", "truncated", "bytes appended", "string length", "count", "word overwritten", "fingerprint"};

    explicit PacketMutator(uint64_t seed) : rng_(seed) {}

    // One mutation of the encoding; `kind` is set to its index in kNames.
    std::vector<uint8_t> mutate(const Encoding &e, size_t &kind) {
        std::vector<uint8_t> b = e.bytes;
        kind = pick(e.counts.empty() ? 6 : 7);
        if (kind >= 4 && e.counts.empty()) {
            ++kind; // no count to replace: the kinds after it
        }
        switch (kind) {
        case 0: // 1..4 bytes after the fingerprint XOR a non-zero value
            for (size_t n = 1 + pick(4); n > 0; --n) {
                b[8 + pick(b.size() - 8)] ^= static_cast<uint8_t>(1 + pick(255));
            }
            break;
        case 1:
            b.resize(pick(b.size()));
            break;
        case 2:
            for (size_t n = 1 + pick(16); n > 0; --n) {
                b.push_back(static_cast<uint8_t>(pick(256)));
            }
            break;
        case 3:
            put32(b, e.string_lengths[pick(e.string_lengths.size())], edge_value(b.size()));
            break;
        case 4:
            put32(b, e.counts[pick(e.counts.size())], edge_value(b.size()));
            break;
        case 5:
            put32(b, 8 + 4 * pick((b.size() - 8) / 4), edge_value(b.size()));
            break;
        default:
            b[pick(8)] ^= static_cast<uint8_t>(1 + pick(255));
            break;
        }
        return b;
    }

private:
    size_t pick(size_t n) { return std::uniform_int_distribution<size_t>(0, n - 1)(rng_); }

    int32_t edge_value(size_t packet_size) {
        const std::array<int64_t, 10> values = {0,
                                                -1,
                                                INT32_MIN,
                                                INT32_MAX,
                                                1,
                                                2,
                                                static_cast<int64_t>(packet_size),
                                                static_cast<int64_t>(packet_size) + 1,
                                                1 << 20,
                                                static_cast<int64_t>(std::uniform_int_distribution<uint32_t>()(rng_))};
        return static_cast<int32_t>(static_cast<uint32_t>(values[pick(values.size())]));
    }

    static void put32(std::vector<uint8_t> &b, size_t at, int32_t v) {
        const auto u = static_cast<uint32_t>(v);
        for (size_t i = 0; i < 4 && at + i < b.size(); ++i) {
            b[at + i] = static_cast<uint8_t>(u >> (24 - 8 * i));
        }
    }

    std::mt19937_64 rng_;
};

} // namespace geotraj::service_test
