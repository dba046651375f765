// The time and sequence check of one series (one kind of sample of one mission): duplicates,
// conflicts, time going back, samples missing by sequence number, time gaps, and the time
// plausibility that keeps one glitched utime from becoming the series' reference.
//
// The method. A sensor stamps each sample with its own clock; the recorder receives it after a
// short, varying delay. Between two samples the sensor time therefore advances by about the
// sampling interval (the nominal interval: the median of the recent steps), or by more when
// samples were lost (their sequence numbers are missing) or the sensor paused (then the receive
// clock advanced as much), or when the logger's clock was set anew. A far-future utime (a
// clock glitch, a flipped bit) is none of these, and the next sample tells it apart:
//
//  - a step of at most kGapFactor nominal intervals per sequence number is regular (samples lost
//    on the way explain a longer step): the sample is accepted;
//  - a longer step (a gap) is held until a later sample decides: one continuing from the held
//    sample confirms the gap (the held samples are accepted, the gap counted); one continuing
//    regularly from the accepted reference shows the held samples were ahead of time: they are
//    rejected as implausible time and never become the reference;
//  - a gap the receive clock does not explain either (the steady time elapsed since the
//    reference plus a window for the delivery delay: a paused logger's samples pass it) is a
//    jump of the sensor clock: it is taken only when kJumpConfirmSamples samples in a row (the
//    held one included) continue one another (a new time base after a logger restart), never on
//    one or two samples;
//  - at the end of the series (close, abort, shutdown) the held samples the receive clock
//    explains are accepted (the last samples after a real gap), the others rejected.
//
// The first sample of a mission is compared with the mission's OPEN (flight management's clock,
// which need not agree with the sensor's: a first sample far from it is held until samples
// continuing it confirm it). A restart resumes from the stored samples: the last one is the
// reference only if it continues the ones before it regularly; otherwise it is held like a gap
// (it may be a glitch stored before this check existed) and removed from storage if what
// follows proves it implausible. Time never goes back within a series: a sample earlier than the
// reference is a duplicate, a conflict or out of order (the caller looks up storage to tell).
#pragma once

#include "service/recorder/inbound_message.hpp"
#include "service/recorder/interval_estimate.hpp"
#include "service/recorder/series_sample.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace geotraj::recorder {

// A step longer than this many nominal intervals is a time gap (issue 11: 1.5 x the nominal rate).
inline constexpr double kGapFactor = 1.5;
// How much later than the receive clock allows a sample may be stamped: the spread of the
// delivery delay (loggers that buffer deliver up to about a second late) ...
inline constexpr int64_t kDeliveryWindowUs = 2'000'000;
// ... plus this many nominal intervals (a low-rate series replayed faster than real time).
inline constexpr int64_t kWindowIntervals = 2;
// Samples in a row that confirm a jump of the sensor clock nothing else explains.
inline constexpr size_t kJumpConfirmSamples = 3;
// Competing held runs kept at once (the oldest is rejected when another starts).
inline constexpr size_t kMaxHeldRuns = 3;

enum class Verdict {
    Accepted,    // stored now (outcome.store), possibly with held samples it confirmed
    Held,        // waits for the samples that follow
    Duplicate,   // the same time and values as the reference or a held sample
    Conflicting, // the same time as the reference or a held sample, other values
    Earlier,     // earlier than the reference: the caller tells duplicate, conflict, out of order
};

template <class Row> struct RejectedSample {
    Row row;
    int64_t step_us = 0; // its time after the reference when it arrived
    bool stored = false; // stored before a restart: to be removed from storage
};

template <class Row> struct SeriesOutcome {
    Verdict verdict = Verdict::Accepted;
    std::vector<Row> store;                       // to store now, in time order
    std::vector<RejectedSample<Row>> implausible; // held samples rejected now
    int64_t missing_by_seq = 0;                   // before the samples accepted now
    std::vector<int64_t> gaps_us;                 // steps of more than kGapFactor nominal intervals
};

template <class Row> class SeriesCheck {
public:
    // The mission's OPEN (its utime on the sensor's time scale, if flight management's clock is
    // right) as the reference of the first sample. A utime <= 0 gives none.
    void anchor(int64_t utime, SteadyTime received) {
        if (utime > 0) {
            anchor_ = Point{utime, 0, received};
        }
    }

    // Continues after the stored samples of a resumed mission (the last few, in time order).
    void resume(const std::vector<Row> &tail, SteadyTime now) {
        ref_.reset();
        runs_.clear();
        interval_ = IntervalEstimate();
        if (tail.empty()) {
            return;
        }
        for (size_t i = 1; i + 1 < tail.size(); ++i) {
            interval_.add(tail[i].utime - tail[i - 1].utime);
        }
        const Row &last = tail.back();
        if (tail.size() >= 2) {
            const Row &before = tail[tail.size() - 2];
            if (nominal_us(last) > 0 && regular({before.utime, before.seq, now}, last, now)) {
                interval_.add(last.utime - before.utime);
                ref_ = Accepted{last, now};
                return;
            }
            ref_ = Accepted{before, now};
        }
        start_run(last, now, true);
    }

    SeriesOutcome<Row> check(const Row &row, SteadyTime received) {
        SeriesOutcome<Row> out;
        if (const Row *same = at(row.utime)) {
            out.verdict = same_measurement(row, *same) ? Verdict::Duplicate : Verdict::Conflicting;
            return out;
        }
        if (ref_ && row.utime < ref_->row.utime) {
            out.verdict = Verdict::Earlier;
            return out;
        }
        if ((ref_ && regular(point(*ref_), row, received)) || (!ref_ && anchor_ && near_anchor(row, received))) {
            reject_runs(out); // a sample in time after the reference: the held ones were ahead of time
            accept(row, received, false, out);
            out.verdict = Verdict::Accepted;
            return out;
        }
        if (Run *run = continued_run(row, received)) {
            run->samples.push_back({row, received, row.utime - run->samples.back().row.utime, false});
            if (run->samples.size() >= (run->explained ? 2 : kJumpConfirmSamples)) {
                confirm(*run, out);
                out.verdict = Verdict::Accepted;
            } else {
                out.verdict = Verdict::Held;
            }
            return out;
        }
        if (runs_.size() == kMaxHeldRuns) {
            reject_run(runs_.front(), out);
            runs_.erase(runs_.begin());
        }
        start_run(row, received, false);
        out.verdict = Verdict::Held;
        return out;
    }

    // The end of the series: held samples the receive clock explains are accepted, the others
    // rejected.
    SeriesOutcome<Row> finish() {
        SeriesOutcome<Row> out;
        std::vector<Held> explained;
        for (const Run &run : runs_) {
            if (run.explained) {
                explained.insert(explained.end(), run.samples.begin(), run.samples.end());
            } else {
                reject_run(run, out);
            }
        }
        runs_.clear();
        std::sort(explained.begin(), explained.end(),
                  [](const Held &a, const Held &b) { return a.row.utime < b.row.utime; });
        for (const Held &h : explained) {
            accept(h.row, h.received, h.stored, out);
        }
        return out;
    }

    // The latest accepted sample, if any.
    const Row *reference() const { return ref_ ? &ref_->row : nullptr; }
    size_t held() const {
        size_t n = 0;
        for (const Run &run : runs_) {
            n += run.samples.size();
        }
        return n;
    }
    // The nominal interval, µs (0 while unknown).
    int64_t interval_us() const { return interval_.known() ? interval_.us() : 0; }

private:
    struct Point {
        int64_t utime = 0;
        int64_t seq = 0;
        SteadyTime received{};
    };
    struct Accepted {
        Row row;
        SteadyTime received{};
    };
    struct Held {
        Row row;
        SteadyTime received{};
        int64_t step_us = 0;
        bool stored = false;
    };
    // Samples continuing one another, after a gap from the reference.
    struct Run {
        std::vector<Held> samples;
        bool explained = false; // the receive clock explains its gap
    };

    static Point point(const Accepted &a) { return {a.row.utime, a.row.seq, a.received}; }

    // The nominal interval: the median step, or before there is one the interval the sample
    // states (IMU dt); 0 when neither is known.
    int64_t nominal_us(const Row &row) const {
        return interval_.known() ? interval_.us() : std::max<int64_t>(0, stated_interval_us(row));
    }

    // The receive clock: a sample may be stamped at most the steady time elapsed since `from`
    // was received, plus the delivery window, after it.
    bool clock_explains(const Point &from, const Row &row, SteadyTime received) const {
        const auto elapsed_us = std::max<int64_t>(
            0, std::chrono::duration_cast<std::chrono::microseconds>(received - from.received).count());
        return row.utime - from.utime <= elapsed_us + kDeliveryWindowUs + kWindowIntervals * nominal_us(row);
    }

    // A step of at most kGapFactor nominal intervals per sequence number (samples lost on the way
    // explain a longer step); the receive clock alone while no interval is known.
    bool regular(const Point &from, const Row &row, SteadyTime received) const {
        const int64_t step = row.utime - from.utime;
        const int64_t nominal = nominal_us(row);
        if (step <= 0) {
            return false;
        }
        if (nominal == 0) {
            return clock_explains(from, row, received);
        }
        const double dseq = std::max(1.0, static_cast<double>(row.seq - from.seq)); // both >= 0 (plausibility)
        return static_cast<double>(step) <= kGapFactor * static_cast<double>(nominal) * dseq;
    }

    // The first sample against the OPEN: within the delivery window before it, or as late as
    // the receive clock allows after it.
    bool near_anchor(const Row &row, SteadyTime received) const {
        return row.utime >= anchor_->utime - kDeliveryWindowUs && clock_explains(*anchor_, row, received);
    }

    const Row *at(int64_t utime) const {
        if (ref_ && ref_->row.utime == utime) {
            return &ref_->row;
        }
        for (const Run &run : runs_) {
            for (const Held &h : run.samples) {
                if (h.row.utime == utime) {
                    return &h.row;
                }
            }
        }
        return nullptr;
    }

    // The held run the sample continues (later than its last sample, as the receive clock
    // allows; a change of rate is followed this way), the latest if several.
    Run *continued_run(const Row &row, SteadyTime received) {
        Run *best = nullptr;
        for (Run &run : runs_) {
            const Held &last = run.samples.back();
            if (row.utime > last.row.utime &&
                clock_explains({last.row.utime, last.row.seq, last.received}, row, received) &&
                (best == nullptr || last.row.utime > best->samples.back().row.utime)) {
                best = &run;
            }
        }
        return best;
    }

    void start_run(const Row &row, SteadyTime received, bool stored) {
        Run run;
        if (ref_) {
            const Point from = point(*ref_);
            run.explained = clock_explains(from, row, received);
            run.samples.push_back({row, received, row.utime - from.utime, stored});
        } else {
            run.explained = anchor_ && near_anchor(row, received);
            run.samples.push_back({row, received, anchor_ ? row.utime - anchor_->utime : 0, stored});
        }
        runs_.push_back(std::move(run));
    }

    void confirm(const Run &run, SeriesOutcome<Row> &out) {
        const Run confirmed = run;
        for (const Run &other : runs_) {
            if (&other != &run) {
                reject_run(other, out);
            }
        }
        runs_.clear();
        for (const Held &h : confirmed.samples) {
            accept(h.row, h.received, h.stored, out);
        }
    }

    void reject_run(const Run &run, SeriesOutcome<Row> &out) const {
        for (const Held &h : run.samples) {
            out.implausible.push_back({h.row, h.step_us, h.stored});
        }
    }

    void reject_runs(SeriesOutcome<Row> &out) {
        for (const Run &run : runs_) {
            reject_run(run, out);
        }
        runs_.clear();
    }

    // Makes the sample the reference; a sample stored before a restart was counted then.
    void accept(const Row &row, SteadyTime received, bool stored, SeriesOutcome<Row> &out) {
        if (ref_ && !stored) {
            const int64_t step = row.utime - ref_->row.utime;
            const int64_t nominal = nominal_us(row);
            if (nominal > 0 && static_cast<double>(step) > kGapFactor * static_cast<double>(nominal)) {
                out.gaps_us.push_back(step);
            }
            const int64_t dseq = row.seq - ref_->row.seq;
            if (dseq > 1) {
                int64_t missing = dseq - 1;
                if (nominal > 0) { // no more samples can be missing than the time step holds
                    const int64_t fit = std::llround(static_cast<double>(step) / static_cast<double>(nominal)) - 1;
                    missing = std::min(missing, std::max<int64_t>(0, fit));
                }
                out.missing_by_seq += missing;
            }
        }
        if (ref_) {
            interval_.add(row.utime - ref_->row.utime);
        }
        ref_ = Accepted{row, received};
        if (!stored) {
            out.store.push_back(row);
        }
    }

    std::optional<Accepted> ref_;
    std::optional<Point> anchor_;
    IntervalEstimate interval_;
    std::vector<Run> runs_;
};

} // namespace geotraj::recorder
