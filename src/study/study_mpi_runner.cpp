#include "study/study_mpi_runner.hpp"

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <iostream>
#include <mutex>
#include <optional>
#include <thread>

#include "core/atomic_file.hpp"
#include "core/hdf5_io.hpp"
#include "core/progress.hpp"
#include "study/study_journal.hpp"
#include "study/study_mpi.hpp"
#include "study/study_phases.hpp"

namespace cf::study {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The messages (tags) of the protocol (study_mpi_runner.hpp).
constexpr int kTagRequest = 1;  // worker -> 0: send one case (no payload)
constexpr int kTagResult = 2;   // worker -> 0: a finished case (JSON: case, metrics), and a request for one more
constexpr int kTagTables = 3;   // worker -> 0: the HDF5 bytes of the result just sent (keep_tables only)
constexpr int kTagAssign = 4;   // 0 -> worker: a case index to run, or -1: nothing more
constexpr int kTagDone = 5;     // worker -> 0: no request outstanding, no case running: this rank has ended

// Polling period of a main thread waiting for messages (OpenMPI's blocking
// receive spins a core; this sleeps). Replies arrive while the next case
// runs (one case queued ahead), so the period never delays a case.
constexpr auto kPoll = std::chrono::milliseconds(2);

json problems_json(const std::vector<Problem>& list) {
  json a = json::array();
  for (const auto& p : list) a.push_back({p.where, p.message});
  return a;
}

std::vector<Problem> problems_from_json(const json& a) {
  std::vector<Problem> list;
  for (const auto& p : a) list.push_back({p.at(0).get<std::string>(), p.at(1).get<std::string>()});
  return list;
}

// Every rank runs `step`. A UserError on any rank makes every rank throw:
// rank 0 with the problems (its own, else the first failing rank's, named),
// the other ranks with none (exit 1 without a second report).
template <class Step>
void on_every_rank(MpiSession& mpi, Step&& step) {
  std::vector<Problem> mine;
  try {
    step();
  } catch (const UserError& e) {
    mine = e.problems();
    if (mine.empty()) mine.push_back({"", e.what()});
  }
  const std::vector<std::string> all = mpi.gather_to_root(mine.empty() ? std::string() : problems_json(mine).dump());
  std::vector<Problem> report;
  if (mpi.rank() == 0) {
    report = mine;
    for (std::size_t r = 1; report.empty() && r < all.size(); ++r)
      if (!all[r].empty())
        for (auto p : problems_from_json(json::parse(all[r]))) {
          p.message = "rank " + std::to_string(r) + ": " + p.message;
          report.push_back(p);
        }
  }
  if (mpi.broadcast_int(report.empty() ? 0 : 1) != 0) {
    mpi.agree_to_end();
    throw UserError(report);  // empty (silent) on ranks other than 0
  }
}

// Rank 0's list of pending cases, taken by its own threads and by requests.
class CaseDealer {
 public:
  CaseDealer(const std::vector<std::size_t>& pending, const StudyRunOptions& o) : pending_(pending), o_(o) {}
  std::optional<std::size_t> take() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopped(o_) || failed_ || next_ >= pending_.size()) return std::nullopt;
    return pending_[next_++];
  }
  void fail(std::string message, int code) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!failed_) failure_ = std::move(message), code_ = code;
    failed_ = true;
  }
  std::optional<std::pair<std::string, int>> failure() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!failed_) return std::nullopt;
    return std::make_pair(failure_, code_);
  }

 private:
  const std::vector<std::size_t>& pending_;
  const StudyRunOptions& o_;
  std::mutex mutex_;
  std::size_t next_ = 0;
  bool failed_ = false;
  std::string failure_;
  int code_ = 0;
};

// A failed case ends the whole job: printed by the rank that ran it, then
// MPI_Abort (the journal keeps every case finished so far).
[[noreturn]] void abort_job(MpiSession& mpi, const std::string& message, int code) {
  std::cerr << (code == 1 ? "error: " : "internal error: ") << "rank " << mpi.rank() << ": " << message << '\n' << std::flush;
  mpi.abort(code);
}

template <class Fn>
void run_guarded(const StudyCase& c, Fn&& fn, const std::function<void(std::string, int)>& on_fail) {
  try {
    fn();
  } catch (const UserError& e) {
    on_fail(c.label() + ": " + e.what(), 1);
  } catch (const std::exception& e) {
    on_fail(c.label() + ": " + e.what(), 2);
  }
}

void serve_as_rank0(MpiSession& mpi, const StudyInputs& in, const std::vector<StudyCase>& cases,
                    const std::vector<std::string>& keys, const std::vector<std::size_t>& pending,
                    std::vector<std::optional<CaseResult>>& results, StudyOutcome& out, const StudyRunOptions& o) {
  CaseDealer dealer(pending, o);
  Progress bar("study " + in.spec.file.filename().string(), cases.size(), progress_mode(o.progress_lines));
  bar.skip(out.resumed);
  std::atomic<std::size_t> ran{0};
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < std::max(1u, o.jobs); ++t)
    pool.emplace_back([&] {
      while (const auto i = dealer.take()) {
        run_guarded(cases[*i], [&] {
          CaseResult r = run_case(in, cases[*i]);
          journal_case(out.journal, cases[*i], keys[*i], r);
          results[*i] = std::move(r);
          ++ran;
          bar.tick();
        }, [&](std::string m, int code) { dealer.fail(std::move(m), code); });
      }
    });
  const auto reply = [&](int dest) {
    const auto i = dealer.take();
    mpi.send(dest, kTagAssign, i ? std::to_string(*i) : std::string("-1"));
  };
  int active = mpi.size() - 1;
  while (active > 0) {
    if (const auto f = dealer.failure()) abort_job(mpi, f->first, f->second);
    const auto e = mpi.probe();
    if (!e) {
      std::this_thread::sleep_for(kPoll);
      continue;
    }
    const std::string msg = mpi.recv(e->source, e->tag);
    if (e->tag == kTagRequest) {
      reply(e->source);
    } else if (e->tag == kTagResult) {
      const json j = json::parse(msg);
      const std::size_t i = j.at("case").get<std::size_t>();
      CaseResult r = case_result_from_json(j);
      run_guarded(cases.at(i), [&] {
        if (in.spec.keep_tables) write_file_atomic(journal_h5(out.journal, i), mpi.recv(e->source, kTagTables));
        journal_entry(out.journal, cases[i], keys[i], r);
      }, [&](std::string m, int code) { abort_job(mpi, m, code); });
      results[i] = std::move(r);
      ++ran;
      bar.tick();
      reply(e->source);
    } else if (e->tag == kTagDone) {
      --active;
    }
  }
  for (auto& t : pool) t.join();
  if (const auto f = dealer.failure()) abort_job(mpi, f->first, f->second);
  out.ran = ran.load();
}

void work_as_rank(MpiSession& mpi, const StudyInputs& in, const std::vector<StudyCase>& cases, const StudyRunOptions& o) {
  struct Finished {
    std::size_t index = 0;
    std::string result, tables;  // JSON; HDF5 bytes (keep_tables)
    std::string failure;
    int code = 0;
  };
  std::mutex mutex;
  std::condition_variable work_cv, main_cv;
  std::deque<std::size_t> queue;
  std::deque<Finished> finished;
  std::size_t running = 0;
  bool closing = false;
  const unsigned jobs = std::max(1u, o.jobs);
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < jobs; ++t)
    pool.emplace_back([&] {
      for (;;) {
        std::size_t i = 0;
        {
          std::unique_lock<std::mutex> lock(mutex);
          work_cv.wait(lock, [&] { return !queue.empty() || closing; });
          if (queue.empty()) return;
          i = queue.front();
          queue.pop_front();
          ++running;
        }
        Finished f;
        f.index = i;
        run_guarded(cases[i], [&] {
          CaseResult r = run_case(in, cases[i]);
          if (r.tables) {  // to bytes through a private temporary file (HDF5 writes files)
            r.tables->name = case_file_stem(i);
            const fs::path tmp = fs::temp_directory_path() /
                                 ("calforge-study-" + std::to_string(::getpid()) + "-" + case_file_stem(i) + ".h5");
            write_h5(tmp, *r.tables);
            f.tables = read_file(tmp);
            fs::remove(tmp);
            r.tables.reset();
          }
          json j = case_entry_json(cases[i], "", r);
          f.result = j.dump();
        }, [&](std::string m, int code) { f.failure = std::move(m), f.code = code; });
        std::lock_guard<std::mutex> lock(mutex);
        finished.push_back(std::move(f));
        --running;
        main_cv.notify_one();
      }
    });
  int outstanding = 0;  // requests without a reply yet
  for (unsigned k = 0; k < jobs + 1; ++k, ++outstanding) mpi.send(0, kTagRequest, "");
  bool no_more = false;
  for (;;) {
    std::deque<Finished> ready;
    bool idle = false;
    {
      std::unique_lock<std::mutex> lock(mutex);
      main_cv.wait_for(lock, kPoll, [&] { return !finished.empty(); });
      ready.swap(finished);
      if (stopped(o)) queue.clear();  // Ctrl-C: no new case here; the running ones finish and are sent
      idle = queue.empty() && running == 0;
    }
    for (auto& f : ready) {
      if (!f.failure.empty()) abort_job(mpi, f.failure, f.code);
      mpi.send(0, kTagResult, f.result);
      if (in.spec.keep_tables) mpi.send(0, kTagTables, f.tables);
      ++outstanding;
    }
    while (const auto e = mpi.probe()) {
      const std::string msg = mpi.recv(e->source, e->tag);
      if (e->tag != kTagAssign) continue;
      --outstanding;
      const long long i = std::stoll(msg);
      if (i < 0) {
        no_more = true;
      } else if (!stopped(o)) {
        std::lock_guard<std::mutex> lock(mutex);
        queue.push_back(static_cast<std::size_t>(i));
        idle = false;
        work_cv.notify_one();
      }
    }
    if ((no_more || stopped(o)) && outstanding == 0 && idle && ready.empty()) {
      std::lock_guard<std::mutex> lock(mutex);
      if (finished.empty() && queue.empty() && running == 0) break;
    }
  }
  {
    std::lock_guard<std::mutex> lock(mutex);
    closing = true;
  }
  work_cv.notify_all();
  for (auto& t : pool) t.join();
  mpi.send(0, kTagDone, "");
}

}  // namespace

StudyOutcome run_study_mpi(const StudySpec& spec, const StudyRunOptions& o) {
  MpiSession& mpi = *o.mpi;
  std::optional<StudyInputs> in;
  std::vector<StudyCase> cases;
  on_every_rank(mpi, [&] {
    in.emplace(load_study_inputs(spec));
    cases = expand_cases(spec);
  });
  StudyOutcome out = outcome_paths(o, cases.size());

  // 1. Every case is checked before anything runs: case i on rank i mod K,
  // on that rank's threads; rank 0 collects the keys and reports the
  // problems (in case order), every rank exits 1.
  std::vector<std::string> keys(cases.size());
  {
    std::vector<std::vector<Problem>> problems(cases.size());
    std::vector<std::size_t> mine;
    for (std::size_t i = static_cast<std::size_t>(mpi.rank()); i < cases.size(); i += static_cast<std::size_t>(mpi.size()))
      mine.push_back(i);
    check_cases(*in, cases, mine, o.jobs, keys, problems);
    json part = json::object();
    for (std::size_t i : mine) part[std::to_string(i)] = {keys[i], problems_json(problems[i])};
    const std::vector<std::string> parts = mpi.gather_to_root(part.dump());
    std::vector<Problem> list;
    if (mpi.rank() == 0) {
      for (const auto& s : parts) {
        const json part_of_rank = json::parse(s);  // named: items() refers to it
        for (const auto& [k, v] : part_of_rank.items()) {
          const std::size_t i = std::stoul(k);
          keys[i] = v.at(0).get<std::string>();
          problems[i] = problems_from_json(v.at(1));
        }
      }
      list = all_problems(problems);
    }
    if (mpi.broadcast_int(list.empty() ? 0 : 1) != 0) {
      mpi.agree_to_end();
      throw UserError(list);  // empty (silent) on ranks other than 0
    }
  }

  // 2. Resume (rank 0): the journal decides what is left.
  std::vector<std::optional<CaseResult>> results(cases.size());
  std::vector<std::size_t> pending;
  on_every_rank(mpi, [&] {
    if (mpi.rank() != 0) return;
    ensure_writable_dir(out.journal);
    pending = pending_cases(spec, keys, out.journal, results);
  });
  out.resumed = cases.size() - pending.size();  // meaningful on rank 0 only

  // 3. Run; 4. rank 0 writes the outputs. Every rank then learns the outcome
  // (0 done, 130 stopped, 1 a user error writing) and ends the same way.
  int status = 0;
  std::optional<UserError> write_error;
  if (mpi.rank() == 0) {
    serve_as_rank0(mpi, *in, cases, keys, pending, results, out, o);
    const bool complete = std::all_of(results.begin(), results.end(), [](const auto& r) { return r.has_value(); });
    if (!complete || stopped(o)) {
      out.interrupted = true;
      status = 130;
    } else {
      try {
        write_outputs(spec, cases, results, out, o);
      } catch (const UserError& e) {
        write_error = e;
        status = 1;
      } catch (const std::exception& e) {
        abort_job(mpi, std::string("writing the study outputs: ") + e.what(), 2);
      }
    }
  } else {
    work_as_rank(mpi, *in, cases, o);
  }
  status = mpi.broadcast_int(status);
  mpi.agree_to_end();
  if (write_error) throw *write_error;
  if (status == 1) throw UserError(std::vector<Problem>{});
  out.interrupted = status == 130;
  return out;
}

}  // namespace cf::study
