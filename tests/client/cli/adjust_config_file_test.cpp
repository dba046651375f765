// YAML settings files: top-level and `engine:` forms, lists, and errors naming the file.
#include "client/cli/adjust_config_file.hpp"
#include "tests/support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

namespace {

using namespace geotraj;

std::string error_of(const std::function<void()> &fn) {
    try {
        fn();
    } catch (const std::exception &e) {
        return e.what();
    }
    return "";
}

TEST(AdjustConfigFile, TopLevelMap) {
    const test::TempDir dir;
    const std::string path = dir.write("c.yaml", "# settings\n"
                                                 "arw_deg_per_sqrt_h: 0.003\n"
                                                 "vrw_mps_per_sqrt_h: 0.02\n"
                                                 "sensor_errors: bias\n"
                                                 "arc_length_s: 120\n"
                                                 "estimate_lever_arm: true\n"
                                                 "lever_arm_m: [0.1, -0.2, -1.5]\n");
    const adjust::AdjustConfig c = client::load_adjust_config(path);
    EXPECT_NEAR(c.arw_rad_per_sqrt_s, 0.003 * M_PI / 180.0 / 60.0, 1e-18);
    EXPECT_NEAR(c.vrw_mps_per_sqrt_s, 0.02 / 60.0, 1e-15);
    EXPECT_EQ(c.sensor_errors, nav::ImuErrorSet::Bias);
    EXPECT_EQ(c.arc_length_s, 120.0);
    EXPECT_TRUE(c.estimate_lever_arm);
    EXPECT_EQ(c.lever_arm_m, Eigen::Vector3d(0.1, -0.2, -1.5));
}

TEST(AdjustConfigFile, EngineSectionOfTheDaemonFile) {
    const test::TempDir dir;
    const std::string path = dir.write("geotrajd.yaml", "lcm:\n"
                                                        "  url: udpm://239.255.76.67:7667\n"
                                                        "storage:\n"
                                                        "  path: /var/lib/geotraj/geotraj.sqlite\n"
                                                        "engine:\n"
                                                        "  sensor_errors: full\n"
                                                        "  lever_arm_m: \"0.5,0,-2\"\n"
                                                        "  output_rate_hz: 10\n");
    const adjust::AdjustConfig c = client::load_adjust_config(path);
    EXPECT_EQ(c.sensor_errors, nav::ImuErrorSet::Full);
    EXPECT_EQ(c.lever_arm_m, Eigen::Vector3d(0.5, 0.0, -2.0));
    EXPECT_EQ(c.output_rate_hz, 10.0);
    EXPECT_EQ(c.arc_length_s, adjust::AdjustConfig{}.arc_length_s); // untouched keys keep their defaults
}

TEST(AdjustConfigFile, DaemonFileWithoutEngineSectionGivesDefaults) {
    const test::TempDir dir;
    const std::string path = dir.write("geotrajd.yaml", "database: /tmp/x.sqlite\nworker:\n  enabled: false\n");
    const adjust::AdjustConfig c = client::load_adjust_config(path);
    EXPECT_EQ(c.sensor_errors, adjust::AdjustConfig{}.sensor_errors);
    EXPECT_EQ(c.arc_length_s, adjust::AdjustConfig{}.arc_length_s);
}

TEST(AdjustConfigFile, UnknownKeyNamesTheKeyAndTheFile) {
    const test::TempDir dir;
    const std::string path = dir.write("c.yaml", "sensor_errors: bias\narc_lenght_s: 60\n");
    const std::string e = error_of([&] { client::load_adjust_config(path); });
    EXPECT_EQ(e.rfind(path + ":2: unknown setting \"arc_lenght_s\"", 0), 0u) << e;
    const std::string in_engine = dir.write("d.yaml", "engine:\n  bogus: 1\n");
    const std::string e2 = error_of([&] { client::load_adjust_config(in_engine); });
    EXPECT_EQ(e2.rfind(in_engine + ":2: unknown setting \"bogus\"", 0), 0u) << e2;
}

TEST(AdjustConfigFile, BadValuesAndRanges) {
    const test::TempDir dir;
    const std::string bad = dir.write("c.yaml", "arc_length_s: 60\nsensor_errors: everything\n");
    EXPECT_EQ(error_of([&] { client::load_adjust_config(bad); }),
              bad + ":2: setting sensor_errors=\"everything\": expected none, bias, bias+scale or full");
    const std::string range = dir.write("r.yaml", "arc_length_s: -5\n");
    EXPECT_EQ(error_of([&] { client::load_adjust_config(range); }),
              range + ": invalid adjustment settings: arc_length_s must be 0 (one arc) or at least 1 s");
    const std::string nested = dir.write("n.yaml", "lever_arm_m: {x: 1}\n");
    EXPECT_EQ(error_of([&] { client::load_adjust_config(nested); }),
              nested + ":1: setting lever_arm_m: expected a value or a list such as [x, y, z]");
    const std::string empty_value = dir.write("e.yaml", "arc_length_s:\n");
    EXPECT_EQ(error_of([&] { client::load_adjust_config(empty_value); }),
              empty_value + ":1: setting arc_length_s has no value");
}

TEST(AdjustConfigFile, NotAMapOrNotYaml) {
    const test::TempDir dir;
    const std::string list = dir.write("l.yaml", "- a\n- b\n");
    EXPECT_EQ(error_of([&] { client::load_adjust_config(list); }),
              list + ":1: expected a map of settings (key: value)");
    const std::string broken = dir.write("b.yaml", "a: [1, 2\n");
    EXPECT_EQ(error_of([&] { client::load_adjust_config(broken); }).rfind(broken + ":", 0), 0u);
    const std::string empty = dir.write("empty.yaml", "");
    EXPECT_EQ(error_of([&] { client::load_adjust_config(empty); }), empty + ": no settings");
    const std::string missing = dir.file("missing.yaml");
    EXPECT_EQ(error_of([&] { client::load_adjust_config(missing); }),
              "cannot open " + missing + ": No such file or directory");
}

// The mounting settings as geotrajd's engine section or an adjust config writes them: the
// angles as a list, the axis map as a string; a bad map names the file and line.
TEST(AdjustConfigFile, ImuMountingSettings) {
    const test::TempDir dir;
    const std::string path = dir.write("geotrajd.yaml", "database: /tmp/x.sqlite\n"
                                                        "engine:\n"
                                                        "  imu_axes: \"-y,-x,-z\"\n"
                                                        "  imu_mounting_deg: [1.5, -2, 3]\n");
    const adjust::AdjustConfig c = client::load_adjust_config(path);
    EXPECT_EQ(adjust::format_imu_axes(c.imu_mounting.axes_sb), "-y,-x,-z");
    EXPECT_LT((c.imu_mounting.euler_rad - Eigen::Vector3d(1.5, -2, 3) * M_PI / 180.0).norm(), 1e-15);
    const std::string bad = dir.write("bad.yaml", "sensor_errors: bias\nimu_axes: x,y,-z\n");
    EXPECT_EQ(error_of([&] { client::load_adjust_config(bad); }),
              bad + ":2: setting imu_axes=\"x,y,-z\": a mirror image (determinant -1), not a rotation: the axes would "
                    "make a left-handed frame; flip the sign of one axis");
}

TEST(AdjustConfigFile, KeyValueOverrides) {
    adjust::AdjustConfig c;
    client::apply_key_value(c, "arc_length_s=mission");
    client::apply_key_value(c, "lever_arm_m=1,2,3");
    EXPECT_EQ(c.arc_length_s, 0.0);
    EXPECT_EQ(c.lever_arm_m, Eigen::Vector3d(1, 2, 3));
    EXPECT_EQ(error_of([&] { client::apply_key_value(c, "arc_length_s"); }), "--set arc_length_s: expected key=value");
    EXPECT_EQ(error_of([&] { client::apply_key_value(c, "nope=1"); }).rfind("unknown setting \"nope\"", 0), 0u);
}

} // namespace
