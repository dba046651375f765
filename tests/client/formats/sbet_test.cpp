// SBET and smrmsg: the reference files made by other software (../shared/data/sbet, values as
// PDAL's reader test lists them in its README) read back exactly, and what the writers write
// reads back bit for bit.
#include "client/formats/sbet.hpp"
#include "tests/support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

using geotraj::client::SbetRecord;
using geotraj::client::SmrmsgRecord;

const std::string kDataDir = std::string(GEOTRAJ_SHARED_DATA) + "/sbet";

// |value - listed| no more than half a unit in the last digit of the listed decimal text
// ("151631.0028360710", "6.2268e-05"): the value rounds to the text as the README lists it.
// (The tighter test: the README and PDAL allow 1e-4.)
void expect_as_listed(double value, const std::string &listed, const std::string &what) {
    const std::size_t e = listed.find_first_of("eE");
    const std::string mantissa = listed.substr(0, e);
    const int exponent = e == std::string::npos ? 0 : std::atoi(listed.c_str() + e + 1);
    const std::size_t dot = mantissa.find('.');
    const int decimals = dot == std::string::npos ? 0 : static_cast<int>(mantissa.size() - dot - 1);
    const double half_unit = 0.5 * std::pow(10.0, exponent - decimals);
    // plus one unit in the last place of the double: the listed decimal itself is rarely a double
    const double ulp = std::nextafter(std::abs(value), INFINITY) - std::abs(value);
    EXPECT_LE(std::abs(value - std::stod(listed)), half_unit + ulp)
        << what << ": read " << value << ", the README lists " << listed;
}

std::vector<double> values(const SbetRecord &r) {
    return {r.time_sow_s, r.lat_rad,    r.lon_rad,      r.alt_m,        r.vel_x_mps,   r.vel_y_mps,
            r.vel_z_mps,  r.roll_rad,   r.pitch_rad,    r.heading_rad,  r.wander_rad,  r.acc_x_mps2,
            r.acc_y_mps2, r.acc_z_mps2, r.rate_x_radps, r.rate_y_radps, r.rate_z_radps};
}

std::vector<double> values(const SmrmsgRecord &r) {
    return {r.time_sow_s,       r.std_north_m,      r.std_east_m,      r.std_down_m,       r.std_vel_north_mps,
            r.std_vel_east_mps, r.std_vel_down_mps, r.std_roll_arcmin, r.std_pitch_arcmin, r.std_heading_arcmin};
}

TEST(Sbet, ReferenceFileReadsAsThePdalReaderExpects) {
    const std::string path = kDataDir + "/2-points.sbet";
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    const std::vector<SbetRecord> records = geotraj::client::read_sbet(path);
    ASSERT_EQ(records.size(), 2u);
    const std::vector<std::vector<std::string>> listed = {
        {"151631.0028360710", "0.5680211852972264", "-2.041654392303940", "107.7152953296560", "-2.332420866600025",
         "-0.3335067504871401", "-0.03093961631767838", "-0.02813407149321339", "-0.02429905393889139",
         "3.046773230278662", "-0.02198414736922658", "0.7859639737752390", "0.7849084719295495", "-0.2978807916450262",
         "6.2268e-05", "0.0093122", "0.0721781"},
        {"151631.0078318641", "0.5680211834722869", "-2.041654392034053", "107.7151424357507", "-2.336228229691271",
         "-0.3324663118952635", "-0.03022948961008987", "-0.02813856631423094", "-0.02425215669392169",
         "3.047131105236811", "-0.02198416007932108", "0.8397590491636475", "0.3252165276637165", "-0.1558883225990844",
         "0.00083797", "0.0073729", "0.0717903"},
    };
    for (std::size_t r = 0; r < records.size(); ++r) {
        const std::vector<double> v = values(records[r]);
        ASSERT_EQ(v.size(), listed[r].size());
        for (std::size_t k = 0; k < v.size(); ++k) {
            expect_as_listed(v[k], listed[r][k], "record " + std::to_string(r) + " field " + std::to_string(k + 1));
        }
    }
    // and in degrees as PDAL shows them, to the README's 1e-4 (its latitude, 32.545149, is
    // 6.8e-5 deg from its own radian value 0.5680211852972264 = 32.5452166 deg)
    constexpr double kDeg = 180.0 / M_PI;
    EXPECT_NEAR(records[0].lat_rad * kDeg, 32.545149, 1e-4);
    EXPECT_NEAR(records[0].lon_rad * kDeg, -116.978180, 1e-4);
    EXPECT_NEAR(records[0].roll_rad * kDeg, -1.611964, 1e-4);
    EXPECT_NEAR(records[0].pitch_rad * kDeg, -1.392233, 1e-4);
    EXPECT_NEAR(records[0].heading_rad * kDeg, 174.567247, 1e-4);
}

TEST(Sbet, ReferenceSmrmsgReadsAsThePdalReaderExpects) {
    const std::string path = kDataDir + "/smrmsg.smrmsg";
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    geotraj::client::SmrmsgReader reader(path);
    const std::vector<std::vector<std::string>> listed = {
        {"536258", "0.056279", "0.057791", "0.070774", "0.006642", "0.008034", "0.008131", "0.236985", "0.239420",
         "3.010802"},
        {"536259", "0.054151", "0.055892", "0.068654", "0.006113", "0.007200", "0.007629", "0.235971", "0.238542",
         "3.010596"},
        {"536260", "0.052268", "0.054339", "0.066672", "0.006119", "0.006675", "0.007411", "0.235108", "0.237804",
         "3.010406"},
    };
    SmrmsgRecord rec;
    int n = 0;
    double last_time = -1.0;
    while (reader.next(rec)) {
        if (n < 3) {
            const std::vector<double> v = values(rec);
            for (std::size_t k = 0; k < v.size(); ++k) {
                expect_as_listed(v[k], listed[static_cast<std::size_t>(n)][k],
                                 "record " + std::to_string(n) + " field " + std::to_string(k + 1));
            }
        }
        EXPECT_GT(rec.time_sow_s, last_time) << "record " << n;
        last_time = rec.time_sow_s;
        ++n;
    }
    EXPECT_EQ(n, 21902); // 1,752,160 bytes / 80
    EXPECT_EQ(reader.records(), 21902);
    EXPECT_EQ(last_time, 536258.0 + 21901.0); // 1 Hz throughout
}

TEST(Sbet, WrittenRecordsReadBackBitForBit) {
    const geotraj::test::TempDir dir;
    std::vector<SbetRecord> sbet;
    std::vector<SmrmsgRecord> smrmsg;
    for (int i = 0; i < 5; ++i) {
        const double t = 300000.0 + 0.005 * i;
        sbet.push_back({t, 0.1 + 1e-9 * i, -2.0, 1e3, 60.0, -1.5, 0.25, 0.01, -0.02, M_PI - 1e-3 * i, 0.0, 0.1, -0.2,
                        9.8e-3, 1e-5, -2e-4, 3e-3 * i});
        smrmsg.push_back({t, 0.01, 0.02, 0.03, 1e-3, 2e-3, 3e-3, 0.5, 0.6, 1.7 + i});
    }
    {
        geotraj::client::SbetWriter w(dir.file("t.sbet"));
        for (const SbetRecord &r : sbet) {
            w.write(r);
        }
        geotraj::client::SmrmsgWriter m(dir.file("t.smrmsg"));
        for (const SmrmsgRecord &r : smrmsg) {
            m.write(r);
        }
        EXPECT_FALSE(std::filesystem::exists(dir.file("t.sbet"))) << "only the temporary file before commit";
        w.commit();
        m.commit();
    }
    EXPECT_EQ(std::filesystem::file_size(dir.file("t.sbet")), 5u * 136u);
    EXPECT_EQ(std::filesystem::file_size(dir.file("t.smrmsg")), 5u * 80u);
    EXPECT_EQ(geotraj::client::read_sbet(dir.file("t.sbet")), sbet);
    EXPECT_EQ(geotraj::client::read_smrmsg(dir.file("t.smrmsg")), smrmsg);
    // the first bytes are the little-endian float64 of the first time
    std::ifstream in(dir.file("t.sbet"), std::ios::binary);
    unsigned char b[8];
    in.read(reinterpret_cast<char *>(b), 8);
    const unsigned char expected[8] = {0, 0, 0, 0, 0x80, 0x4f, 0x12, 0x41}; // 300000.0
    for (int i = 0; i < 8; ++i) {
        EXPECT_EQ(b[i], expected[i]) << "byte " << i;
    }
}

TEST(Sbet, UncommittedWriterLeavesNoFile) {
    const geotraj::test::TempDir dir;
    {
        geotraj::client::SbetWriter w(dir.file("t.sbet"));
        w.write(SbetRecord{});
    }
    EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(Sbet, TruncatedAndMissingFilesAreErrors) {
    const geotraj::test::TempDir dir;
    const std::string bad = dir.write("bad.sbet", std::string(200, '\0'));
    try {
        geotraj::client::read_sbet(bad);
        FAIL() << "no error";
    } catch (const std::runtime_error &e) {
        EXPECT_EQ(std::string(e.what()), bad + ": 200 bytes is not a whole number of 136-byte SBET records");
    }
    try {
        geotraj::client::read_smrmsg(dir.file("none.smrmsg"));
        FAIL() << "no error";
    } catch (const std::runtime_error &e) {
        EXPECT_EQ(std::string(e.what()), "cannot open " + dir.file("none.smrmsg") + ": No such file or directory");
    }
    try {
        geotraj::client::SbetWriter w(dir.file("no/such/dir/x.sbet"));
        FAIL() << "no error";
    } catch (const std::runtime_error &e) {
        EXPECT_EQ(std::string(e.what()),
                  "cannot write " + dir.file("no/such/dir/x.sbet") + ": No such file or directory");
    }
}

} // namespace
