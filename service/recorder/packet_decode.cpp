#include "service/recorder/packet_decode.hpp"

#include <cstdint>
#include <cstring>
#include <exception>
#include <string>

namespace geotraj::recorder {
namespace {

// A cursor over the LCM encoding (big-endian integers, strings as int32 length including the
// terminating NUL, then the bytes) that records the first problem it meets.
class Walk {
public:
    Walk(const void *data, size_t size) : bytes_(static_cast<const uint8_t *>(data)), size_(size) {}

    bool fingerprint(int64_t expected, const char *type) {
        uint64_t hash = 0;
        if (!read(8, "fingerprint", hash)) {
            return false;
        }
        if (static_cast<int64_t>(hash) != expected) {
            return fail("the fingerprint is not the one of " + std::string(type));
        }
        return true;
    }

    bool skip(size_t n, const char *field) {
        if (size_ - pos_ < n) {
            return fail(ends_inside(field));
        }
        pos_ += n;
        return true;
    }

    bool boolean(const char *field) {
        uint64_t b = 0;
        if (!read(1, field, b)) {
            return false;
        }
        if (b > 1) {
            return fail("boolean '" + std::string(field) + "' is " + std::to_string(b) + at(pos_ - 1));
        }
        return true;
    }

    bool string(const char *field) {
        const size_t start = pos_;
        uint64_t raw = 0;
        if (!read(4, field, raw)) {
            return false;
        }
        const auto length = static_cast<int32_t>(static_cast<uint32_t>(raw));
        if (length < 1 || static_cast<size_t>(length) > size_ - pos_) {
            return fail("string '" + std::string(field) + "' has length " + std::to_string(length) + at(start) + " (" +
                        std::to_string(size_ - pos_) + " bytes left)");
        }
        const auto n = static_cast<size_t>(length);
        if (bytes_[pos_ + n - 1] != 0) {
            return fail("string '" + std::string(field) + "'" + at(start) + " is not NUL-terminated");
        }
        if (std::memchr(bytes_ + pos_, 0, n - 1) != nullptr) {
            return fail("string '" + std::string(field) + "'" + at(start) + " holds a NUL byte");
        }
        pos_ += n;
        return true;
    }

    // An int32 element count; each element takes at least `element_bytes`.
    bool count(int32_t &n, size_t element_bytes, const char *field) {
        const size_t start = pos_;
        uint64_t raw = 0;
        if (!read(4, field, raw)) {
            return false;
        }
        n = static_cast<int32_t>(static_cast<uint32_t>(raw));
        if (n < 0 || static_cast<size_t>(n) > (size_ - pos_) / element_bytes) {
            return fail(std::string(field) + " = " + std::to_string(n) + at(start) + " does not fit in the " +
                        std::to_string(size_ - pos_) + " bytes left");
        }
        return true;
    }

    bool end() {
        if (pos_ != size_) {
            const size_t left = size_ - pos_;
            return fail(std::to_string(left) + (left == 1 ? " byte" : " bytes") + " after the end of the message");
        }
        return true;
    }

    const std::string &why() const { return why_; }

private:
    bool read(size_t n, const char *field, uint64_t &value) {
        if (size_ - pos_ < n) {
            return fail(ends_inside(field));
        }
        value = 0;
        for (size_t i = 0; i < n; ++i) {
            value = (value << 8) | bytes_[pos_ + i];
        }
        pos_ += n;
        return true;
    }

    static std::string at(size_t pos) { return " at byte " + std::to_string(pos); }
    std::string ends_inside(const char *field) const {
        return "the packet (" + std::to_string(size_) + " bytes) ends inside '" + std::string(field) + "'" + at(pos_);
    }
    bool fail(std::string why) {
        why_ = std::move(why);
        return false;
    }

    const uint8_t *bytes_;
    size_t size_;
    size_t pos_ = 0;
    std::string why_;
};

// The layouts follow lcmtypes/*.lcm field by field.
bool walk(Walk &w, const geotraj::imu_t *) {
    return w.fingerprint(geotraj::imu_t::getHash(), "geotraj.imu_t") && w.skip(8, "utime") && w.skip(8, "seq") &&
           w.string("source") && w.skip(3 * 8, "dtheta") && w.skip(3 * 8, "dvel") && w.skip(8, "dt") && w.end();
}

bool walk(Walk &w, const geotraj::dgps_t *) {
    return w.fingerprint(geotraj::dgps_t::getHash(), "geotraj.dgps_t") && w.skip(8, "utime") && w.skip(8, "seq") &&
           w.string("source") && w.skip(3 * 8, "lat_deg, lon_deg, height_m") &&
           w.skip(3 * 8, "std_n_m, std_e_m, std_d_m") && w.boolean("has_velocity") && w.skip(3 * 8, "vel_ned") &&
           w.skip(3 * 8, "std_vel_ned_mps") && w.skip(1, "fix_type") && w.skip(2, "num_sats") && w.end();
}

bool walk(Walk &w, const geotraj::mission_t *) {
    int32_t n = 0;
    constexpr size_t kSettingBytes = 2 * 5; // a key and a value, each at least a length and a NUL
    if (!(w.fingerprint(geotraj::mission_t::getHash(), "geotraj.mission_t") && w.skip(8, "utime") &&
          w.string("mission") && w.string("source") && w.skip(1, "action") &&
          w.count(n, kSettingBytes, "num_settings"))) {
        return false;
    }
    for (int32_t i = 0; i < n; ++i) {
        if (!w.string("setting_keys")) {
            return false;
        }
    }
    for (int32_t i = 0; i < n; ++i) {
        if (!w.string("setting_values")) {
            return false;
        }
    }
    return w.end();
}

template <class M> std::optional<Message> decode_as(const void *data, size_t size, std::string &why) {
    Walk w(data, size);
    if (!walk(w, static_cast<const M *>(nullptr))) {
        why = w.why();
        return std::nullopt;
    }
    M msg;
    try {
        if (msg.decode(data, 0, static_cast<int>(size)) != static_cast<int>(size)) {
            why = "the decoder refused it";
            return std::nullopt;
        }
    } catch (const std::exception &e) {
        why = std::string("the decoder failed: ") + e.what();
        return std::nullopt;
    }
    return Message(std::move(msg));
}

} // namespace

std::optional<Message> decode_packet(Kind kind, const void *data, size_t size, std::string &why) {
    if (size > static_cast<size_t>(INT32_MAX)) {
        why = "the packet is larger than an LCM message can be";
        return std::nullopt;
    }
    switch (kind) {
    case Kind::Imu:
        return decode_as<geotraj::imu_t>(data, size, why);
    case Kind::Dgps:
        return decode_as<geotraj::dgps_t>(data, size, why);
    case Kind::Mission:
        return decode_as<geotraj::mission_t>(data, size, why);
    }
    why = "unknown kind of message";
    return std::nullopt;
}

} // namespace geotraj::recorder
