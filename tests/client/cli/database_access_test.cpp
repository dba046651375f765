// Finding the database, the mission and the solution a client command works on, in a file
// made through the worker's own code path (tests/support/processed_mission.hpp).
#include "client/cli/database_access.hpp"

#include "storage/mission_repo.hpp"
#include "storage/solution_repo.hpp"
#include "tests/support/processed_mission.hpp"
#include "tests/support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>
#include <string>

namespace geotraj::client {
namespace {

template <class Fn> std::string error_of(Fn fn) {
    try {
        fn();
    } catch (const std::runtime_error &e) {
        return e.what();
    }
    return "no error";
}

class DatabaseAccess : public ::testing::Test {
protected:
    static void SetUpTestSuite() { flight_ = new test::Flight(test::short_survey_flight(180.0, 100.0)); }
    static void TearDownTestSuite() { delete flight_; }

    static test::Flight *flight_;
    test::TempDir dir_;
    std::string db_path_ = (dir_.path() / "geotraj.sqlite").string();
};
test::Flight *DatabaseAccess::flight_ = nullptr;

TEST_F(DatabaseAccess, PicksTheNewestGoodSolutionAndNamesWhatIsMissing) {
    int64_t good_id = 0;
    int64_t truth_id = 0;
    {
        storage::Database db(db_path_);
        test::store_flight(db, "flight-1", "SIM1", *flight_);
        test::store_flight(db, "no-dgps", "SIM2", *flight_, false);
        const auto outcomes = test::run_queued_jobs(db);
        ASSERT_EQ(outcomes.size(), 2U);
        ASSERT_TRUE(outcomes[0].ok);
        ASSERT_FALSE(outcomes[1].ok);
        good_id = outcomes[0].solution_id;
        storage::MissionRepo(db).create("recording", "SIM3", flight_->imu.samples.front().utime);
        truth_id = test::store_truth_solution(db, storage::MissionRepo(db).find_by_name("flight-1")->id, *flight_);
    }
    const auto db = open_database({db_path_, ""});
    ASSERT_TRUE(db->read_only());
    const storage::MissionRow flight1 = find_mission(*db, "flight-1");
    EXPECT_EQ(select_solution(*db, flight1, std::nullopt).id, truth_id); // the newest ok one
    EXPECT_EQ(select_solution(*db, flight1, good_id).id, good_id);
    EXPECT_EQ(error_of([&] { find_mission(*db, "nope"); }), "no mission named 'nope' in " + db_path_);
    EXPECT_EQ(error_of([&] { select_solution(*db, flight1, 999); }), "mission 'flight-1' has no solution 999");
    EXPECT_EQ(error_of([&] { select_solution(*db, find_mission(*db, "recording"), std::nullopt); }),
              "mission 'recording' has no solution yet (state: recording)");
    const std::string failed = error_of([&] { select_solution(*db, find_mission(*db, "no-dgps"), std::nullopt); });
    EXPECT_EQ(failed.rfind("mission 'no-dgps' has no good solution: the latest, ", 0), 0U) << failed;
    EXPECT_NE(failed.find("DGPS"), std::string::npos) << failed;
}

TEST_F(DatabaseAccess, TheDatabasePathComesFromDbThenTheConfig) {
    std::ofstream(dir_.path() / "geotrajd.yaml") << "database: " << db_path_ << "\n";
    EXPECT_EQ(resolve_database_path({"/x/y.sqlite", (dir_.path() / "geotrajd.yaml").string()}), "/x/y.sqlite");
    EXPECT_EQ(resolve_database_path({"", (dir_.path() / "geotrajd.yaml").string()}), db_path_);
    EXPECT_EQ(error_of([&] {
                  open_database({(dir_.path() / "absent.sqlite").string(), ""});
              }),
              "cannot open database " + (dir_.path() / "absent.sqlite").string() + ": no such file");
    std::ofstream(dir_.path() / "junk.sqlite") << "this is not a database, just text\n";
    const std::string junk = error_of([&] { open_database({(dir_.path() / "junk.sqlite").string(), ""}); });
    EXPECT_EQ(junk.rfind("cannot open database " + (dir_.path() / "junk.sqlite").string() + ": ", 0), 0U) << junk;
}

} // namespace
} // namespace geotraj::client
