#include "study/study_phases.hpp"

#include <algorithm>
#include <stdexcept>

#include "core/atomic_file.hpp"
#include "core/hdf5_io.hpp"
#include "core/parallel.hpp"
#include "study/study_cases_table.hpp"
#include "study/study_journal.hpp"

namespace cf::study {
namespace fs = std::filesystem;

void check_cases(const StudyInputs& in, const std::vector<StudyCase>& cases, const std::vector<std::size_t>& which,
                 unsigned jobs, std::vector<std::string>& keys, std::vector<std::vector<Problem>>& problems) {
  parallel_for(which.size(), std::max(1u, jobs), [&](std::size_t k) {
    const std::size_t i = which[k];
    try {
      keys[i] = case_key(in.spec, check_case(in, cases[i]));
    } catch (const UserError& e) {
      for (const auto& p : e.problems()) problems[i].push_back({location(in.spec.file), cases[i].label() + ": " + p.str()});
    }
  });
}

std::vector<Problem> all_problems(const std::vector<std::vector<Problem>>& problems) {
  std::vector<Problem> list;
  for (const auto& v : problems) list.insert(list.end(), v.begin(), v.end());
  return list;
}

StudyOutcome outcome_paths(const StudyRunOptions& o, std::size_t total) {
  StudyOutcome out;
  out.total = total;
  out.h5 = o.out;
  out.csv = fs::path(o.out).replace_extension(".csv");
  out.journal = study_journal_dir(o.out);
  return out;
}

bool stopped(const StudyRunOptions& o) { return o.stop != nullptr && o.stop->load(); }

void write_outputs(const StudySpec& spec, const std::vector<StudyCase>& cases, std::vector<std::optional<CaseResult>>& results,
                   const StudyOutcome& out, const StudyRunOptions& o) {
  std::vector<CaseResult> done;
  for (auto& r : results) done.push_back(std::move(*r));
  for (std::size_t i = 1; i < done.size(); ++i) {
    bool same = done[i].metrics.size() == done[0].metrics.size();
    for (std::size_t m = 0; same && m < done[i].metrics.size(); ++m) same = done[i].metrics[m].name == done[0].metrics[m].name;
    if (!same) throw std::runtime_error("study: case " + std::to_string(i) + " has different metrics than case 0");
  }
  const TableSet table = cases_table(spec, cases, done);
  table.validate();
  std::vector<TableSet> sets{table};
  if (spec.keep_tables)
    for (std::size_t i = 0; i < cases.size(); ++i) sets.push_back(read_case_tables(out.journal, i));
  write_h5(out.h5, sets);
  write_file_atomic(out.csv, cases_csv(table));
  if (o.remove_journal) fs::remove_all(out.journal);
}

}  // namespace cf::study
