// The recorder's time and sequence check of one series (service/recorder/series_check.hpp):
// regular streams, duplicates and conflicts, far-future utimes (clock glitches, flipped bits)
// that must never become the reference, the first sample, logger pauses, clock steps, lost
// samples, the end of a series and the resume after a restart.
#include "service/recorder/series_check.hpp"
#include "storage/samples.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <vector>

namespace geotraj::recorder {
namespace {

using namespace std::chrono_literals;
using storage::DgpsRow;
using storage::ImuRow;

constexpr int64_t kT0 = 1'400'000'000'000'000; // µs, GPS time scale
constexpr int64_t kImuUs = 5'000;              // 200 Hz
constexpr int64_t kDgpsUs = 1'000'000;         // 1 Hz
const SteadyTime kS0 = SteadyTime{} + 10h;     // the receive clock at kT0

ImuRow imu(int64_t seq, int64_t utime) {
    ImuRow r;
    r.mission_id = 1;
    r.utime = utime;
    r.seq = seq;
    r.dt_s = 0.005;
    r.dtheta_rad = {1e-6 * static_cast<double>(seq), -2e-6, 3e-7};
    r.dvel_mps = {0.001, -0.0004, -0.049};
    return r;
}
ImuRow imu(int64_t i) { return imu(i, kT0 + i * kImuUs); }

DgpsRow fix(int64_t i) {
    DgpsRow r;
    r.mission_id = 1;
    r.utime = kT0 + i * kDgpsUs;
    r.seq = i;
    r.lat_rad = 0.8 + 1e-8 * static_cast<double>(i);
    r.lon_rad = 0.2;
    r.h_m = 600.0;
    r.std_ned_m = {0.02, 0.02, 0.05};
    r.fix_type = 4;
    r.num_sats = 11;
    return r;
}

// Received in real time, 300 µs after its own time.
SteadyTime live(int64_t utime) { return kS0 + std::chrono::microseconds(utime - kT0 + 300); }

// A series and everything its outcomes said, summed up.
template <class Row> struct Fed {
    SeriesCheck<Row> series;
    std::vector<Row> stored;
    std::vector<RejectedSample<Row>> implausible;
    int64_t missing = 0;
    std::vector<int64_t> gaps_us;

    void take(const SeriesOutcome<Row> &o) {
        stored.insert(stored.end(), o.store.begin(), o.store.end());
        implausible.insert(implausible.end(), o.implausible.begin(), o.implausible.end());
        missing += o.missing_by_seq;
        gaps_us.insert(gaps_us.end(), o.gaps_us.begin(), o.gaps_us.end());
    }
    Verdict feed(const Row &row, SteadyTime received) {
        const SeriesOutcome<Row> o = series.check(row, received);
        take(o);
        return o.verdict;
    }
    Verdict feed(const Row &row) { return feed(row, live(row.utime)); }
    void finish() { take(series.finish()); }
    bool stored_in_order() const {
        for (size_t i = 1; i < stored.size(); ++i) {
            if (stored[i].utime <= stored[i - 1].utime) {
                return false;
            }
        }
        return true;
    }
};

TEST(SeriesCheck, AcceptsARegularStreamAndTellsDuplicatesConflictsAndEarlierSamples) {
    Fed<ImuRow> f;
    f.series.anchor(kT0, kS0);
    for (int64_t i = 0; i < 100; ++i) {
        EXPECT_EQ(f.feed(imu(i)), Verdict::Accepted) << i;
    }
    EXPECT_EQ(f.stored.size(), 100u);
    EXPECT_EQ(f.series.interval_us(), kImuUs);
    EXPECT_EQ(f.feed(imu(99)), Verdict::Duplicate);
    ImuRow resent = imu(99);
    resent.seq = 7; // the same measurement under another counter
    EXPECT_EQ(f.feed(resent), Verdict::Duplicate);
    ImuRow other = imu(99);
    other.dvel_mps[2] = -0.05;
    EXPECT_EQ(f.feed(other), Verdict::Conflicting);
    EXPECT_EQ(f.feed(imu(50)), Verdict::Earlier);
    EXPECT_EQ(f.feed(imu(100)), Verdict::Accepted);
    EXPECT_EQ(f.stored.size(), 101u);
    EXPECT_TRUE(f.implausible.empty());
    EXPECT_EQ(f.missing, 0);
    EXPECT_TRUE(f.gaps_us.empty());
}

// One sample of a 200 Hz stream with one bit of its utime flipped, for every bit from 13 (8 ms,
// more than the 7.5 ms a step may take) to 62: the glitched sample is rejected, every other
// sample is stored, none twice and all in order.
TEST(SeriesCheck, AFlippedUtimeBitNeverLocksOutTheSamplesAfterIt) {
    for (int bit = 13; bit <= 62; ++bit) {
        Fed<ImuRow> f;
        f.series.anchor(kT0, kS0);
        constexpr int64_t kGlitched = 50;
        for (int64_t i = 0; i < 200; ++i) {
            ImuRow row = imu(i);
            if (i == kGlitched) {
                row.utime ^= int64_t{1} << bit;
            }
            const Verdict v = f.feed(row, live(imu(i).utime));
            if (i == kGlitched && row.utime > imu(i).utime) {
                EXPECT_EQ(v, Verdict::Held) << "bit " << bit;
            }
        }
        f.finish();
        ASSERT_EQ(f.stored.size(), 199u) << "bit " << bit;
        EXPECT_TRUE(f.stored_in_order()) << "bit " << bit;
        for (const ImuRow &r : f.stored) {
            EXPECT_NE(r.seq, kGlitched) << "bit " << bit;
        }
        if ((imu(kGlitched).utime & (int64_t{1} << bit)) == 0) { // the flip moved it ahead: held, then rejected
            ASSERT_EQ(f.implausible.size(), 1u) << "bit " << bit;
            EXPECT_EQ(f.implausible[0].row.seq, kGlitched);
            EXPECT_FALSE(f.implausible[0].stored);
        }
        EXPECT_EQ(f.missing, 1) << "bit " << bit; // the glitched sample counts as missing
    }
}

TEST(SeriesCheck, AFarFutureDgpsFixIsRejected) {
    Fed<DgpsRow> f;
    f.series.anchor(kT0, kS0);
    for (int64_t i = 0; i < 60; ++i) {
        DgpsRow row = fix(i);
        if (i == 30) {
            row.utime += int64_t{1} << 31; // 36 minutes ahead
        }
        f.feed(row, live(fix(i).utime));
    }
    f.finish();
    EXPECT_EQ(f.stored.size(), 59u);
    ASSERT_EQ(f.implausible.size(), 1u);
    EXPECT_EQ(f.implausible[0].row.seq, 30);
    EXPECT_EQ(f.implausible[0].step_us, (int64_t{1} << 31) + kDgpsUs);
}

// The first sample of the mission glitched: compared with the mission's OPEN, or, without a
// usable OPEN time, outvoted by the three samples that continue one another.
TEST(SeriesCheck, AGlitchedFirstSampleIsRejected) {
    for (const int64_t open_utime : {kT0 - 1'000, int64_t{0}}) {
        Fed<ImuRow> f;
        f.series.anchor(open_utime, kS0);
        ImuRow first = imu(0);
        first.utime += int64_t{1} << 40;
        EXPECT_EQ(f.feed(first, live(kT0)), Verdict::Held);
        for (int64_t i = 1; i < 100; ++i) {
            f.feed(imu(i));
        }
        EXPECT_EQ(f.stored.size(), 99u) << "OPEN at " << open_utime;
        ASSERT_EQ(f.implausible.size(), 1u);
        EXPECT_EQ(f.implausible[0].row.seq, 0);
        EXPECT_TRUE(f.stored_in_order());
    }
}

TEST(SeriesCheck, TwoGlitchesInARowDoNotMakeANewTimeBase) {
    Fed<ImuRow> f;
    f.series.anchor(kT0, kS0);
    for (int64_t i = 0; i < 200; ++i) {
        ImuRow row = imu(i);
        if (i == 50 || i == 51) { // a stuck clock bit, for two samples
            row.utime += int64_t{1} << 40;
        }
        f.feed(row, live(imu(i).utime));
    }
    EXPECT_EQ(f.stored.size(), 198u);
    EXPECT_EQ(f.implausible.size(), 2u);
}

// The logger stops for two minutes: its utime and the receive clock advance together, so the
// gap is real (held for one sample, then accepted and counted). Replayed 20 times faster than
// real time the receive clock does not explain the gap, and three samples confirm it instead.
TEST(SeriesCheck, ALoggerPauseIsAcceptedAlsoWhenReplayedFast) {
    constexpr int64_t kPauseUs = 120'000'000;
    for (const double speed : {1.0, 20.0}) {
        Fed<ImuRow> f;
        f.series.anchor(kT0, kS0);
        for (int64_t i = 0; i < 300; ++i) {
            const int64_t utime = kT0 + i * kImuUs + (i >= 100 ? kPauseUs : 0);
            const auto received = kS0 + std::chrono::microseconds(std::llround((utime - kT0) / speed) + 300);
            f.feed(imu(i, utime), received);
        }
        EXPECT_EQ(f.stored.size(), 300u) << "speed " << speed;
        EXPECT_TRUE(f.implausible.empty());
        ASSERT_EQ(f.gaps_us.size(), 1u);
        EXPECT_EQ(f.gaps_us[0], kPauseUs + kImuUs);
        EXPECT_EQ(f.missing, 0);
    }
}

// A logger restart sets its clock an hour ahead and its counter back to 0: nothing explains the
// step, so it is taken once three samples continue it. A clock set back is never taken: time
// does not go back within a series.
TEST(SeriesCheck, ASensorClockStepIsTakenWhenThreeSamplesContinueIt) {
    Fed<ImuRow> f;
    f.series.anchor(kT0, kS0);
    for (int64_t i = 0; i < 100; ++i) {
        f.feed(imu(i));
    }
    const int64_t later = imu(99).utime + 3'600'000'000;
    const SteadyTime restarted = live(imu(99).utime) + 2s;
    EXPECT_EQ(f.feed(imu(0, later), restarted), Verdict::Held);
    EXPECT_EQ(f.feed(imu(1, later + kImuUs), restarted + 5ms), Verdict::Held);
    EXPECT_EQ(f.feed(imu(2, later + 2 * kImuUs), restarted + 10ms), Verdict::Accepted);
    EXPECT_EQ(f.stored.size(), 103u);
    EXPECT_EQ(f.gaps_us.size(), 1u);
    EXPECT_EQ(f.feed(imu(3, later + 3 * kImuUs), restarted + 15ms), Verdict::Accepted);
    EXPECT_EQ(f.feed(imu(0, kT0 - 3'600'000'000), restarted + 3s), Verdict::Earlier);
    EXPECT_TRUE(f.implausible.empty());
}

// Samples lost on the way: their sequence numbers explain the gap, the sample after it is
// accepted at once. A far-future sample still held at the end of the series is rejected.
TEST(SeriesCheck, LostSamplesExplainAGapAndAHeldGlitchIsRejectedAtTheEnd) {
    Fed<ImuRow> f;
    f.series.anchor(kT0, kS0);
    for (int64_t i = 0; i < 50; ++i) {
        f.feed(imu(i));
    }
    EXPECT_EQ(f.feed(imu(60)), Verdict::Accepted);
    EXPECT_EQ(f.missing, 10);
    EXPECT_EQ(f.gaps_us, std::vector<int64_t>{11 * kImuUs});
    EXPECT_EQ(f.feed(imu(61)), Verdict::Accepted);
    EXPECT_EQ(f.feed(imu(75)), Verdict::Accepted); // after 13 lost ones
    f.finish();
    EXPECT_EQ(f.stored.size(), 53u);
    EXPECT_EQ(f.missing, 23);

    Fed<ImuRow> g;
    g.series.anchor(kT0, kS0);
    for (int64_t i = 0; i < 50; ++i) {
        g.feed(imu(i));
    }
    ImuRow glitch = imu(50);
    glitch.utime += int64_t{1} << 40;
    EXPECT_EQ(g.feed(glitch, live(imu(50).utime)), Verdict::Held);
    g.finish();
    EXPECT_EQ(g.stored.size(), 50u);
    EXPECT_EQ(g.implausible.size(), 1u);
}

TEST(SeriesCheck, AFlippedSequenceNumberCountsNoMissingSamples) {
    Fed<ImuRow> f;
    f.series.anchor(kT0, kS0);
    for (int64_t i = 0; i < 20; ++i) {
        ImuRow row = imu(i);
        if (i == 10) {
            row.seq ^= int64_t{1} << 40;
        }
        EXPECT_EQ(f.feed(row), Verdict::Accepted);
    }
    EXPECT_EQ(f.missing, 0);
}

TEST(SeriesCheck, FollowsAChangeOfRate) {
    Fed<ImuRow> f;
    f.series.anchor(kT0, kS0);
    int64_t utime = kT0;
    for (int64_t i = 0; i < 300; ++i) {
        utime += i < 100 ? kImuUs : 2 * kImuUs; // 200 Hz, then 100 Hz
        f.feed(imu(i, utime), live(utime));
    }
    f.finish();
    EXPECT_EQ(f.stored.size(), 300u);
    EXPECT_TRUE(f.implausible.empty());
    EXPECT_EQ(f.series.interval_us(), 2 * kImuUs);
}

std::vector<ImuRow> stored_rows(int64_t from, int64_t to) {
    std::vector<ImuRow> rows;
    for (int64_t i = from; i < to; ++i) {
        rows.push_back(imu(i));
    }
    return rows;
}

TEST(SeriesCheck, ResumesAfterTheStoredSamples) {
    Fed<ImuRow> f;
    const SteadyTime restart = kS0 + 1h;
    f.series.anchor(kT0, restart);
    f.series.resume(stored_rows(0, 17), restart);
    for (int64_t i = 0; i < 16; ++i) {
        EXPECT_EQ(f.feed(imu(i), restart + 1ms), Verdict::Earlier) << i;
    }
    EXPECT_EQ(f.feed(imu(16), restart + 1ms), Verdict::Duplicate);
    for (int64_t i = 17; i < 40; ++i) {
        EXPECT_EQ(f.feed(imu(i), restart + 1ms), Verdict::Accepted) << i;
    }
    EXPECT_EQ(f.stored.size(), 23u);
}

// A far-future sample stored before the check existed (it locked the series out then): after
// the restart it is held, not the reference, and the samples that follow remove it.
TEST(SeriesCheck, AStoredGlitchIsHeldAfterARestartAndRemovedByWhatFollows) {
    ImuRow glitch = imu(16);
    glitch.utime += int64_t{1} << 40;
    std::vector<ImuRow> tail = stored_rows(0, 16);
    tail.push_back(glitch);
    const SteadyTime restart = kS0 + 1h;

    // Restarted at once: the stream continues from the sample before the glitch.
    Fed<ImuRow> f;
    f.series.anchor(kT0, restart);
    f.series.resume(tail, restart);
    EXPECT_EQ(f.series.reference()->seq, 15);
    EXPECT_EQ(f.series.held(), 1u);
    EXPECT_EQ(f.feed(imu(16), restart + 1ms), Verdict::Accepted);
    ASSERT_EQ(f.implausible.size(), 1u);
    EXPECT_TRUE(f.implausible[0].stored);
    EXPECT_EQ(f.implausible[0].row.utime, glitch.utime);

    // Restarted ten minutes later (everything between was rejected behind the glitch): the
    // sequence numbers explain the gap and the glitch goes.
    Fed<ImuRow> g;
    g.series.anchor(kT0, restart);
    g.series.resume(tail, restart);
    constexpr int64_t kLater = 120'000;
    EXPECT_EQ(g.feed(imu(kLater), restart + 1ms), Verdict::Accepted);
    EXPECT_EQ(g.feed(imu(kLater + 1), restart + 6ms), Verdict::Accepted);
    EXPECT_EQ(g.stored.size(), 2u);
    ASSERT_EQ(g.implausible.size(), 1u);
    EXPECT_TRUE(g.implausible[0].stored);

    // The only stored sample is the glitch: the OPEN's time decides.
    Fed<ImuRow> h;
    h.series.anchor(kT0, restart);
    h.series.resume({glitch}, restart);
    EXPECT_EQ(h.series.reference(), nullptr);
    EXPECT_EQ(h.feed(imu(1), restart + 1ms), Verdict::Accepted);
    ASSERT_EQ(h.implausible.size(), 1u);
    EXPECT_TRUE(h.implausible[0].stored);

    // A stored gap the sequence explains is the reference.
    std::vector<ImuRow> gap_tail = stored_rows(0, 16);
    gap_tail.push_back(imu(26));
    Fed<ImuRow> k;
    k.series.anchor(kT0, restart);
    k.series.resume(gap_tail, restart);
    EXPECT_EQ(k.feed(imu(27), restart + 1ms), Verdict::Accepted);
    EXPECT_EQ(k.stored.size(), 1u) << "the stored sample is not stored again";
    EXPECT_TRUE(k.implausible.empty());
    EXPECT_EQ(k.missing, 0) << "its missing samples were counted when it was stored";
}

} // namespace
} // namespace geotraj::recorder
