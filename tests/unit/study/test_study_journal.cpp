// The study journal: a matching entry is reused, a stale one reruns its
// case, and a damaged one (a JSON that does not parse, a tables file that is
// not HDF5 or fails its checksum) is set aside as <name>.broken with one
// line on stderr, and its case runs again: it never blocks a study.
#include "study/study_journal.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/hdf5_io.hpp"
#include "core/provenance.hpp"
#include "support/test_support.hpp"

namespace cf {
namespace {
namespace fs = std::filesystem;

StudyCase make_case(std::size_t index) {
  StudyCase c;
  c.index = index;
  return c;
}

// One metric, and a curve {value, value + 1, value + 2} as the case's tables.
CaseResult result_with_tables(double value) {
  CaseResult r;
  r.metrics.push_back({"fuel_g", "g", "fuel", value});
  TableSet t;
  t.description = "one case";
  t.provenance = make_provenance(test::calib_dir() / "scooter_rex.toml", {});
  t.tables.push_back({"fuel_curve_g", "g", "fuel over speed", {{"speed_kmh", "km/h", "speed", {0, 10, 20}}},
                      {value, value + 1, value + 2}, {}});
  r.tables = t;
  return r;
}

// A journal of `n` cases (keys "k<i>", metric value 10 i), tables kept.
struct Journal {
  test::TempDir dir;
  fs::path path = dir / "s.cases";
  StudySpec spec;
  std::vector<std::string> keys;
  explicit Journal(std::size_t n) {
    fs::create_directories(path);
    spec.keep_tables = true;
    for (std::size_t i = 0; i < n; ++i) {
      keys.push_back("k" + std::to_string(i));
      CaseResult r = result_with_tables(10.0 * static_cast<double>(i));
      study::journal_case(path, make_case(i), keys[i], r);
      EXPECT_FALSE(r.tables) << "the tables went to the journal";
    }
  }
  std::vector<std::size_t> pending(std::vector<std::optional<CaseResult>>& results) const {
    results.assign(keys.size(), std::nullopt);
    return study::pending_cases(spec, keys, path, results);
  }
};

TEST(StudyJournal, FilesAreNamedAfterTheCaseAndAMatchingEntryIsReused) {
  Journal j(3);
  EXPECT_EQ(study::case_file_stem(3), "case_000003");
  EXPECT_TRUE(fs::is_regular_file(j.path / "case_000002.json"));
  EXPECT_TRUE(fs::is_regular_file(j.path / "case_000002.h5"));
  std::vector<std::optional<CaseResult>> results;
  testing::internal::CaptureStderr();
  EXPECT_TRUE(j.pending(results).empty());
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  for (std::size_t i = 0; i < 3; ++i) {
    ASSERT_TRUE(results[i]);
    ASSERT_EQ(results[i]->metrics.size(), 1u);
    EXPECT_EQ(results[i]->metrics[0].value, 10.0 * static_cast<double>(i));
  }
  EXPECT_EQ(study::read_case_tables(j.path, 1).tables.at(0).values, (std::vector<double>{10, 11, 12}));
}

TEST(StudyJournal, AStaleKeyOrAMissingTablesFileRerunsTheCaseSilently) {
  Journal j(3);
  j.keys[0] = "another build";
  fs::remove(j.path / "case_000002.h5");
  std::vector<std::optional<CaseResult>> results;
  testing::internal::CaptureStderr();
  EXPECT_EQ(j.pending(results), (std::vector<std::size_t>{0, 2}));
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_TRUE(fs::exists(j.path / "case_000000.json")) << "a stale entry is overwritten when the case reruns";
}

TEST(StudyJournal, ADamagedTablesFileIsSetAsideWithOneLineAndItsCaseRunsAgain) {
  Journal j(3);
  const fs::path h5 = j.path / "case_000001.h5";
  std::string bytes = test::read_text(h5);
  bytes.resize(bytes.size() / 2);  // truncated
  test::write_text(h5, bytes);
  std::vector<std::optional<CaseResult>> results;
  testing::internal::CaptureStderr();
  EXPECT_EQ(j.pending(results), (std::vector<std::size_t>{1}));
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_FALSE(fs::exists(h5));
  EXPECT_EQ(test::read_text(j.path / "case_000001.h5.broken"), bytes) << "set aside, not deleted";
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_NE(err.find(h5.generic_string()), std::string::npos) << err;
  EXPECT_NE(err.find("set aside as case_000001.h5.broken, case 1 runs again"), std::string::npos) << err;
  // The case ran again: journaled anew, the next resume reuses everything.
  CaseResult r = result_with_tables(10.0);
  study::journal_case(j.path, make_case(1), j.keys[1], r);
  testing::internal::CaptureStderr();
  EXPECT_TRUE(j.pending(results).empty());
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST(StudyJournal, ATablesFileWithAFlippedValueFailsItsChecksumAndIsSetAside) {
  Journal j(2);
  const fs::path h5 = j.path / "case_000001.h5";
  std::string bytes = test::read_text(h5);
  // Case 1's curve {10, 11, 12} as doubles: flip a bit of the 11.
  const double eleven = 11.0;
  const std::string needle(reinterpret_cast<const char*>(&eleven), sizeof eleven);
  const auto at = bytes.find(needle);
  ASSERT_NE(at, std::string::npos);
  bytes[at + 1] = static_cast<char>(bytes[at + 1] ^ 0x01);
  test::write_text(h5, bytes);
  std::vector<std::optional<CaseResult>> results;
  testing::internal::CaptureStderr();
  EXPECT_EQ(j.pending(results), (std::vector<std::size_t>{1}));
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_TRUE(fs::exists(j.path / "case_000001.h5.broken"));
  EXPECT_NE(err.find("is damaged ("), std::string::npos) << err;
}

TEST(StudyJournal, AnEntryThatDoesNotParseIsSetAsideAndItsCaseRunsAgain) {
  Journal j(2);
  test::write_text(j.path / "case_000000.json", "{\"case\": 0, \"key\": \"k0\", \"metr");
  std::vector<std::optional<CaseResult>> results;
  testing::internal::CaptureStderr();
  EXPECT_EQ(j.pending(results), (std::vector<std::size_t>{0}));
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_TRUE(fs::exists(j.path / "case_000000.json.broken"));
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_NE(err.find("set aside as case_000000.json.broken, case 0 runs again"), std::string::npos) << err;
}

TEST(StudyJournal, UnreadableTablesAtWriteTimeNameTheFileToDelete) {
  Journal j(1);
  const fs::path h5 = j.path / "case_000000.h5";
  test::write_text(h5, "not HDF5");
  try {
    study::read_case_tables(j.path, 0);
    FAIL() << "no error";
  } catch (const UserError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0].where, h5.generic_string());
    EXPECT_NE(e.problems()[0].message.find("delete it and run the study again"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cf
