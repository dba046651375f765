#include "client/formats/sbet.hpp"

#include <array>
#include <bit>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace geotraj::client {

namespace {

static_assert(sizeof(SbetRecord) == kSbetValues * sizeof(double), "SbetRecord is 17 doubles");
static_assert(sizeof(SmrmsgRecord) == kSmrmsgValues * sizeof(double), "SmrmsgRecord is 10 doubles");
static_assert(std::endian::native == std::endian::little || std::endian::native == std::endian::big);

// IEEE-754 binary64, little-endian on disk whatever the host order.
double decode_le(const unsigned char *p) {
    uint64_t bits = 0;
    for (int i = 7; i >= 0; --i) {
        bits = (bits << 8) | p[i];
    }
    return std::bit_cast<double>(bits);
}

void encode_le(double v, unsigned char *p) {
    uint64_t bits = std::bit_cast<uint64_t>(v);
    for (int i = 0; i < 8; ++i) {
        p[i] = static_cast<unsigned char>(bits & 0xffU);
        bits >>= 8;
    }
}

std::shared_ptr<std::FILE> open_records(const std::string &path, std::size_t record_bytes, const char *kind) {
    std::shared_ptr<std::FILE> f(std::fopen(path.c_str(), "rb"), [](std::FILE *p) {
        if (p != nullptr) {
            std::fclose(p);
        }
    });
    if (!f) {
        throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
    }
    if (std::fseek(f.get(), 0, SEEK_END) != 0) {
        throw std::runtime_error("cannot read " + path + ": " + std::strerror(errno));
    }
    const long size = std::ftell(f.get());
    std::rewind(f.get());
    if (size < 0 || static_cast<std::size_t>(size) % record_bytes != 0) {
        throw std::runtime_error(path + ": " + std::to_string(size) + " bytes is not a whole number of " +
                                 std::to_string(record_bytes) + "-byte " + kind + " records");
    }
    return f;
}

template <std::size_t N> bool read_values(std::FILE *f, const std::string &path, double *out) {
    std::array<unsigned char, N * 8> buf{};
    const std::size_t got = std::fread(buf.data(), 1, buf.size(), f);
    if (got == 0 && std::feof(f) != 0) {
        return false;
    }
    if (got != buf.size()) {
        throw std::runtime_error("cannot read " + path + ": file ends inside a record");
    }
    for (std::size_t i = 0; i < N; ++i) {
        out[i] = decode_le(buf.data() + 8 * i);
    }
    return true;
}

template <std::size_t N> void write_values(OutputFile &out, const double *values) {
    std::array<unsigned char, N * 8> buf{};
    for (std::size_t i = 0; i < N; ++i) {
        encode_le(values[i], buf.data() + 8 * i);
    }
    if (std::fwrite(buf.data(), 1, buf.size(), out.get()) != buf.size()) {
        out.check();
        throw std::runtime_error("cannot write " + out.path());
    }
}

} // namespace

SbetReader::SbetReader(const std::string &path) : file_(open_records(path, kSbetValues * 8, "SBET")), path_(path) {}

bool SbetReader::next(SbetRecord &record) {
    std::array<double, kSbetValues> v{};
    if (!read_values<kSbetValues>(file_.get(), path_, v.data())) {
        return false;
    }
    record = {v[0], v[1],  v[2],  v[3],  v[4],  v[5],  v[6],  v[7], v[8],
              v[9], v[10], v[11], v[12], v[13], v[14], v[15], v[16]};
    ++records_;
    return true;
}

SmrmsgReader::SmrmsgReader(const std::string &path)
    : file_(open_records(path, kSmrmsgValues * 8, "smrmsg")), path_(path) {}

bool SmrmsgReader::next(SmrmsgRecord &record) {
    std::array<double, kSmrmsgValues> v{};
    if (!read_values<kSmrmsgValues>(file_.get(), path_, v.data())) {
        return false;
    }
    record = {v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9]};
    ++records_;
    return true;
}

std::vector<SbetRecord> read_sbet(const std::string &path) {
    SbetReader reader(path);
    std::vector<SbetRecord> out;
    for (SbetRecord r; reader.next(r);) {
        out.push_back(r);
    }
    return out;
}

std::vector<SmrmsgRecord> read_smrmsg(const std::string &path) {
    SmrmsgReader reader(path);
    std::vector<SmrmsgRecord> out;
    for (SmrmsgRecord r; reader.next(r);) {
        out.push_back(r);
    }
    return out;
}

void SbetWriter::write(const SbetRecord &r) {
    const std::array<double, kSbetValues> v{r.time_sow_s,   r.lat_rad,     r.lon_rad,    r.alt_m,      r.vel_x_mps,
                                            r.vel_y_mps,    r.vel_z_mps,   r.roll_rad,   r.pitch_rad,  r.heading_rad,
                                            r.wander_rad,   r.acc_x_mps2,  r.acc_y_mps2, r.acc_z_mps2, r.rate_x_radps,
                                            r.rate_y_radps, r.rate_z_radps};
    write_values<kSbetValues>(out_, v.data());
    ++records_;
}

void SmrmsgWriter::write(const SmrmsgRecord &r) {
    const std::array<double, kSmrmsgValues> v{
        r.time_sow_s,       r.std_north_m,      r.std_east_m,      r.std_down_m,       r.std_vel_north_mps,
        r.std_vel_east_mps, r.std_vel_down_mps, r.std_roll_arcmin, r.std_pitch_arcmin, r.std_heading_arcmin};
    write_values<kSmrmsgValues>(out_, v.data());
    ++records_;
}

} // namespace geotraj::client
