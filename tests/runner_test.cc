// The suite runner's own machinery. The batch bound of runs.csv's fsyncs (bench/runner.h, SyncSchedule), on a
// simulated clock: no wall-clock assertion. The runner's loop is replayed against arbitrary row times: every row is covered by an fsync that
// starts less than one period after it was written, at most one fsync starts per period, and a lone row is
// synced at once.
#include <algorithm>
#include <cstddef>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bench/runner.h"
#include "bench/suite.h"
#include "core/planner.h"

namespace vsplan {
namespace {

// Replays RunCases' syncing thread: it wakes at every row (when nothing was pending) and at NextStart() (when
// rows are pending), and starts an fsync when Due. Returns the start time of the fsync covering each row.
std::vector<double> CoveringSyncStarts(const std::vector<double>& row_times, double period, std::vector<double>* starts) {
  SyncSchedule schedule(period);
  std::vector<double> covered(row_times.size(), -1.0);
  size_t written = 0, synced = 0;
  double now = 0.0;
  while (synced < row_times.size()) {
    // The next wake-up: the next row if nothing is pending, else the batch's due time.
    const double next_row = written < row_times.size() ? row_times[written] : 1e300;
    const double wake = written == synced ? next_row : std::max(now, schedule.NextStart());
    now = wake;
    while (written < row_times.size() && row_times[written] <= now) ++written;
    if (schedule.Due(written > synced, now)) {
      schedule.Started(now);
      starts->push_back(now);
      for (size_t k = synced; k < written; ++k) covered[k] = now;
      synced = written;
    }
  }
  return covered;
}

TEST(SyncSchedule, EveryRowIsCoveredWithinOnePeriodAndFsyncsAreBatched) {
  const double period = kSyncPeriodS;
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    // Bursts of fast rows (many per period), slow rows, and quiet spells.
    std::vector<double> t;
    double now = 0.0;
    std::exponential_distribution<double> gap(trial % 3 == 0 ? 2000.0 : trial % 3 == 1 ? 50.0 : 3.0);
    for (int k = 0; k < 500; ++k) t.push_back(now += gap(rng));
    std::vector<double> starts;
    const std::vector<double> covered = CoveringSyncStarts(t, period, &starts);
    for (size_t k = 0; k < t.size(); ++k) {
      ASSERT_GE(covered[k], t[k]) << "trial " << trial << " row " << k;
      ASSERT_LT(covered[k] - t[k], period + 1e-12) << "trial " << trial << " row " << k;
    }
    for (size_t k = 1; k < starts.size(); ++k) ASSERT_GE(starts[k] - starts[k - 1], period - 1e-12);
    // Batched: no more fsyncs than periods in the run (plus the first).
    EXPECT_LE(static_cast<double>(starts.size()), (t.back() - t.front()) / period + 2.0);
  }
}

TEST(SyncSchedule, ARowAfterAQuietSpellIsSyncedAtOnce) {
  SyncSchedule s(0.1);
  EXPECT_FALSE(s.Due(false, 0.0));
  EXPECT_TRUE(s.Due(true, 0.0));
  s.Started(0.0);
  EXPECT_FALSE(s.Due(true, 0.05));
  EXPECT_DOUBLE_EQ(s.NextStart(), 0.1);
  EXPECT_TRUE(s.Due(true, 0.1));
  EXPECT_TRUE(s.Due(true, 7.0));
  EXPECT_FALSE(s.Due(false, 7.0));
}

// The eager checks run on several threads and still report the error the serial order meets first.
TEST(ValidateSuiteCases, SeveralThreadsReportTheSerialFirstError) {
  const std::string text =
      "name: t\n"
      "scenarios:\n"
      "  - family: random_displacement\n"
      "    count: 40\n"
      "planners:\n"
      "  - name: potential_field\n"
      "variants:\n"
      "  - name: good\n"
      "  - name: bad\n"
      "    set: {control.gain: -1}\n";
  std::string serial;
  {
    Suite suite;
    std::string error;
    ASSERT_TRUE(LoadSuiteFromString(text, "t.yaml", BuiltinRegistry(), &suite, &error)) << error;
    ASSERT_FALSE(ValidateSuiteCases(&suite, BuiltinRegistry(), &serial, 1));
    EXPECT_NE(serial.find("variant 'bad'"), std::string::npos) << serial;
  }
  for (int trial = 0; trial < 10; ++trial) {
    Suite suite;
    std::string error;
    ASSERT_TRUE(LoadSuiteFromString(text, "t.yaml", BuiltinRegistry(), &suite, &error)) << error;
    EXPECT_FALSE(ValidateSuiteCases(&suite, BuiltinRegistry(), &error, 4));
    EXPECT_EQ(error, serial);
  }
  // A good suite passes on several threads with the same plan_time_limit_s as on one.
  const std::string good = text.substr(0, text.find("  - name: bad"));
  Suite one, four;
  std::string error;
  ASSERT_TRUE(LoadSuiteFromString(good, "t.yaml", BuiltinRegistry(), &one, &error)) << error;
  ASSERT_TRUE(LoadSuiteFromString(good, "t.yaml", BuiltinRegistry(), &four, &error)) << error;
  ASSERT_TRUE(ValidateSuiteCases(&one, BuiltinRegistry(), &error, 1)) << error;
  ASSERT_TRUE(ValidateSuiteCases(&four, BuiltinRegistry(), &error, 4)) << error;
  EXPECT_EQ(one.plan_time_limit_s, four.plan_time_limit_s);
  EXPECT_GT(one.plan_time_limit_s, 0.0);
}

}  // namespace
}  // namespace vsplan
