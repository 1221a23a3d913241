#include "study/study_threads.hpp"

#include <algorithm>
#include <atomic>

#include "core/atomic_file.hpp"
#include "core/parallel.hpp"
#include "core/progress.hpp"
#include "study/study_journal.hpp"
#include "study/study_phases.hpp"

namespace cf::study {

StudyOutcome run_study_threads(const StudySpec& spec, const StudyRunOptions& o) {
  const StudyInputs in = load_study_inputs(spec);
  const std::vector<StudyCase> cases = expand_cases(spec);
  StudyOutcome out = outcome_paths(o, cases.size());

  // 1. Every case is checked before anything runs.
  std::vector<std::string> keys(cases.size());
  {
    std::vector<std::vector<Problem>> problems(cases.size());
    std::vector<std::size_t> all(cases.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    check_cases(in, cases, all, o.jobs, keys, problems);
    if (auto list = all_problems(problems); !list.empty()) throw UserError(list);
  }

  // 2. Resume: finished cases with a matching journal entry are kept.
  ensure_writable_dir(out.journal);
  std::vector<std::optional<CaseResult>> results(cases.size());
  const std::vector<std::size_t> pending = pending_cases(spec, keys, out.journal, results);
  out.resumed = cases.size() - pending.size();

  // 3. Run the rest; each finished case is journaled at once.
  {
    Progress bar("study " + spec.file.filename().string(), cases.size(), progress_mode(o.progress_lines));
    bar.skip(out.resumed);
    std::atomic<std::size_t> ran{0};
    parallel_for(pending.size(), std::max(1u, o.jobs), [&](std::size_t k) {
      if (stopped(o)) return;
      const std::size_t i = pending[k];
      CaseResult r = run_case(in, cases[i]);
      journal_case(out.journal, cases[i], keys[i], r);
      results[i] = std::move(r);
      ++ran;
      bar.tick();
    });
    out.ran = ran.load();
  }
  if (stopped(o)) {
    out.interrupted = true;
    return out;
  }
  write_outputs(spec, cases, results, out, o);
  return out;
}

}  // namespace cf::study
