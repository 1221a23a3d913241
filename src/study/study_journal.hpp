// The journal of a study: what makes an interrupted or killed study resume.
//
// Each finished case is a small file in the journal folder
// <out without .h5>.cases/: case_000003.json (its metrics and the key it was
// computed under) and, when the spec keeps tables, case_000003.h5 (its
// tables), both written atomically, the tables first: the JSON entry marks
// the case done. A case is reused when its entry matches the key (the
// calforge build, the case's inputs hash and the pipeline's options: see
// case_key), so results never mix builds.
//
// A damaged entry (a JSON that does not parse, a tables file HDF5 cannot
// read or whose checksum fails) never blocks a study: it is set aside as
// <name>.broken, one line on stderr says so, and the case runs again.
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/table_set.hpp"
#include "study/study_pipeline.hpp"
#include "study/study_runner.hpp"  // study_journal_dir
#include "study/study_spec.hpp"

namespace cf::study {

// "case_000003": the stem of case 3's journal files (and its table set's name).
std::string case_file_stem(std::size_t index);
std::filesystem::path journal_json(const std::filesystem::path& journal, std::size_t index);
std::filesystem::path journal_h5(const std::filesystem::path& journal, std::size_t index);

// What makes a finished case reusable: the calforge build (version, commit
// and the running executable's bytes), the case's inputs hash and the
// pipeline's options. SHA-256 hex.
std::string case_key(const StudySpec& s, const std::string& inputs_sha256);

// A journal entry's JSON (case, label, key, metrics) and the result it holds.
nlohmann::json case_entry_json(const StudyCase& c, const std::string& key, const CaseResult& r);
CaseResult case_result_from_json(const nlohmann::json& j);

// Resume: the indices of the cases without a usable entry, in case order;
// results[i] is filled for the others. Damaged entries are set aside (see
// above).
std::vector<std::size_t> pending_cases(const StudySpec& spec, const std::vector<std::string>& keys,
                                       const std::filesystem::path& journal,
                                       std::vector<std::optional<CaseResult>>& results);

// Journals one finished case: its tables (if kept; moved out of r), then the
// JSON entry. journal_entry writes the entry alone (under MPI rank 0 writes
// it for a case a worker rank ran, after that rank's table bytes).
void journal_case(const std::filesystem::path& journal, const StudyCase& c, const std::string& key, CaseResult& r);
void journal_entry(const std::filesystem::path& journal, const StudyCase& c, const std::string& key,
                   const CaseResult& r);

// The tables of journaled case `index`. Throws UserError naming the file
// (to delete before running the study again) if it cannot be read.
TableSet read_case_tables(const std::filesystem::path& journal, std::size_t index);

}  // namespace cf::study
