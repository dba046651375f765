// The recorder's writer-thread work (Ingest) on a real SQLite file, without LCM: duplicates,
// conflicts and samples out of order told apart against what is stored, glitched times
// rejected, a glitch stored before a restart removed, held samples decided at the close and at
// shutdown.
#include "service/recorder/ingest.hpp"
#include "service/recorder/sample_conversion.hpp"
#include "service_test_util.hpp"
#include "storage/database.hpp"
#include "storage/mission_repo.hpp"
#include "storage/sample_reader.hpp"
#include "storage/sample_writer.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <memory>

namespace geotraj::recorder {
namespace {

using namespace std::chrono_literals;
using service_test::dgps_msg;
using service_test::imu_msg;
using service_test::kImuPeriodUs;
using service_test::kT0;
using service_test::mission_msg;

class IngestTest : public ::testing::Test {
protected:
    IngestTest() { config_.auto_close_after = 1h; }

    void start() {
        db_ = std::make_unique<storage::Database>(dir_.path() / "geotraj.sqlite");
        ingest_ = std::make_unique<Ingest>(*db_, config_, counters_);
    }
    // Received in real time: the receive clock advances with the message's own time.
    template <class M> void send(const M &m) { ingest_->process({m, steady_at(m.utime)}); }
    SteadyTime steady_at(int64_t utime) const { return s0_ + std::chrono::microseconds(utime - kT0); }

    int64_t mission_id(const std::string &name) { return storage::MissionRepo(*db_).find_by_name(name)->id; }

    service_test::TempDir dir_;
    RecorderConfig config_;
    RecorderCounters counters_;
    std::unique_ptr<storage::Database> db_;
    std::unique_ptr<Ingest> ingest_;
    SteadyTime s0_ = std::chrono::steady_clock::now();
};

// Sent again, sent with other values, sent late: each counted by its own reason, against the
// previous sample or against storage, and only the first of each time is stored.
TEST_F(IngestTest, DuplicatesConflictsAndLateSamplesAreCountedApart) {
    start();
    send(mission_msg("m", "P", geotraj::mission_t::OPEN));
    for (int64_t i = 0; i < 100; ++i) {
        send(imu_msg("P", i));
    }
    send(imu_msg("P", 99)); // the previous sample again
    send(imu_msg("P", 50)); // a stored one again
    auto other = imu_msg("P", 99);
    other.dvel[0] = 0.5;
    send(other); // the previous sample's time, other values
    other = imu_msg("P", 50);
    other.dvel[0] = 0.5;
    send(other); // a stored sample's time, other values
    auto late = imu_msg("P", 60);
    late.utime -= kImuPeriodUs / 2; // between two stored samples
    send(late);
    send(mission_msg("m", "P", geotraj::mission_t::CLOSE, kT0 + 1'000'000));
    const RecorderStats s = counters_.snapshot();
    EXPECT_EQ(s.imu_stored, 100);
    EXPECT_EQ(s.rejected_duplicate, 2);
    EXPECT_EQ(s.rejected_conflicting, 2);
    EXPECT_EQ(s.rejected_out_of_order, 1);
    EXPECT_EQ(s.imu_rejected, 5);
    EXPECT_EQ(storage::SampleReader(*db_).count_imu(mission_id("m")), 100);
}

// One IMU and one DGPS message far in the future amid a recording: rejected as implausible time,
// and every sample after them is stored.
TEST_F(IngestTest, GlitchedTimesAreRejectedAndLockNothingOut) {
    start();
    send(mission_msg("m", "P", geotraj::mission_t::OPEN));
    for (int64_t i = 0; i < 2000; ++i) {
        auto m = imu_msg("P", i);
        if (i == 1000) {
            m.utime += int64_t{1} << 40;
        }
        ingest_->process({m, steady_at(imu_msg("P", i).utime)});
        if (i % 200 == 0) {
            auto f = dgps_msg("P", i / 200);
            if (i == 800) {
                f.utime += int64_t{1} << 33;
            }
            ingest_->process({f, steady_at(dgps_msg("P", i / 200).utime)});
        }
    }
    send(mission_msg("m", "P", geotraj::mission_t::CLOSE, kT0 + 10'000'000));
    const RecorderStats s = counters_.snapshot();
    EXPECT_EQ(s.imu_stored, 1999);
    EXPECT_EQ(s.dgps_stored, 9);
    EXPECT_EQ(s.rejected_implausible_time, 2);
    EXPECT_EQ(s.imu_rejected + s.dgps_rejected, 2);
    EXPECT_EQ(s.missing_by_seq, 2); // the two glitched samples never arrived with a usable time
    storage::SampleReader reader(*db_);
    EXPECT_EQ(reader.count_imu(mission_id("m")), 1999);
    EXPECT_EQ(reader.last_imu(mission_id("m"))->utime, imu_msg("P", 1999).utime);
}

// A far-future IMU sample and DGPS fix stored before this check existed locked the mission out;
// restarted, the recorder resumes after the samples before them, removes them once the stream
// shows them implausible, and records the rest.
TEST_F(IngestTest, AGlitchStoredBeforeARestartIsRemovedAndTheMissionContinues) {
    int64_t id = 0;
    {
        storage::Database db(dir_.path() / "geotraj.sqlite");
        id = storage::MissionRepo(db).create("old", "P", kT0).id;
        storage::SampleWriter writer(db);
        for (int64_t i = 0; i < 100; ++i) {
            writer.add(to_row(imu_msg("P", i), id));
        }
        auto glitch = imu_msg("P", 100);
        glitch.utime += int64_t{1} << 40;
        writer.add(to_row(glitch, id));
        for (int64_t i = 0; i < 3; ++i) {
            auto fix = dgps_msg("P", i);
            fix.utime += i == 2 ? int64_t{1} << 35 : 0;
            writer.add(to_row(fix, id));
        }
        writer.flush();
    }
    start();
    ASSERT_EQ(ingest_->resume(steady_at(imu_msg("P", 100).utime)), 1u);
    for (int64_t i = 100; i < 1000; ++i) { // the stream goes on where the glitch stopped it
        send(imu_msg("P", i));
        if (i % 200 == 0) {
            send(dgps_msg("P", i / 200));
        }
    }
    send(mission_msg("old", "P", geotraj::mission_t::CLOSE, kT0 + 5'000'000));
    const RecorderStats s = counters_.snapshot();
    EXPECT_EQ(s.imu_stored, 900);
    EXPECT_EQ(s.dgps_stored, 3); // fix 1 came again (a duplicate), then 2, 3, 4
    EXPECT_EQ(s.rejected_duplicate, 1);
    EXPECT_EQ(s.rejected_implausible_time, 2);
    storage::SampleReader reader(*db_);
    EXPECT_EQ(reader.count_imu(id), 1000);
    EXPECT_EQ(reader.last_imu(id)->utime, imu_msg("P", 999).utime);
    EXPECT_EQ(reader.count_dgps(id), 5);
    EXPECT_EQ(reader.last_dgps(id)->utime, dgps_msg("P", 4).utime);
    const auto summary = storage::MissionRepo(*db_).summary(id);
    EXPECT_EQ(summary->imu_count, 1000) << "the mission's count follows the removal";
    EXPECT_EQ(summary->dgps_count, 5);
}

// The last sample of a series after a real pause (the receive clock passed as well) is held
// for the next one; a close or a shutdown stores it. A far-future one is rejected instead.
TEST_F(IngestTest, HeldSamplesAreDecidedAtTheCloseAndAtShutdown) {
    start();
    for (const char *source : {"A", "B"}) {
        send(mission_msg(std::string("m") + source, source, geotraj::mission_t::OPEN));
        for (int64_t i = 0; i < 100; ++i) {
            send(imu_msg(source, i));
        }
        auto paused = imu_msg(source, 100);
        paused.utime += 10'000'000;
        send(paused); // 10 s later, received 10 s later
        auto glitch = dgps_msg(source, 1);
        send(dgps_msg(source, 0));
        glitch.utime += int64_t{1} << 40;
        ingest_->process({glitch, steady_at(dgps_msg(source, 1).utime)});
    }
    send(mission_msg("mA", "A", geotraj::mission_t::CLOSE, kT0 + 20'000'000));
    ingest_->stop(); // B stays recording
    const RecorderStats s = counters_.snapshot();
    EXPECT_EQ(s.imu_stored, 202);
    EXPECT_EQ(s.dgps_stored, 2);
    EXPECT_EQ(s.rejected_implausible_time, 2);
    EXPECT_EQ(s.imu_time_gaps, 2);
    storage::SampleReader reader(*db_);
    EXPECT_EQ(reader.count_imu(mission_id("mA")), 101);
    EXPECT_EQ(reader.count_imu(mission_id("mB")), 101);
    EXPECT_EQ(storage::MissionRepo(*db_).find_by_name("mB")->state, storage::MissionState::Recording);
}

} // namespace
} // namespace geotraj::recorder
