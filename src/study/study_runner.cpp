#include "study/study_runner.hpp"

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <functional>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "calforge/version.hpp"
#include "core/atomic_file.hpp"
#include "core/format.hpp"
#include "core/hdf5_io.hpp"
#include "core/parallel.hpp"
#include "core/progress.hpp"
#include "core/provenance.hpp"
#include "core/sha256.hpp"
#include "study/study_mpi.hpp"
#include "study/study_pipeline.hpp"

namespace cf {
namespace fs = std::filesystem;
using nlohmann::json;

fs::path study_journal_dir(const fs::path& out) {
  fs::path p = out;
  p.replace_extension(".cases");
  return p;
}

namespace {

std::string case_file_stem(std::size_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "case_%06zu", index);
  return buf;
}

// A case's journal files: the JSON entry that marks it done, and its tables.
fs::path journal_json(const fs::path& journal, std::size_t index) { return journal / (case_file_stem(index) + ".json"); }
fs::path journal_h5(const fs::path& journal, std::size_t index) { return journal / (case_file_stem(index) + ".h5"); }

// The running program's own bytes: any rebuild (a model change not yet
// committed included) makes earlier journal entries stale.
const std::string& build_identity() {
  static const std::string id = [] {
    std::string v = std::string(kVersion) + "|" + kGitCommit;
    try {
      v += "|" + sha256_hex(read_file("/proc/self/exe"));
    } catch (const std::exception&) {
      // No /proc (not Linux): version and commit only.
    }
    return v;
  }();
  return id;
}

// What makes a finished case reusable: the calforge build, the case's inputs
// (config + components + overrides) and the pipeline's options.
std::string case_key(const StudySpec& s, const std::string& inputs_sha256) {
  std::string k = build_identity() + "|" + inputs_sha256 + "|" + s.pipeline + "|" +
                  s.ev.regen_method + "|" + (s.keep_tables ? "tables" : "no-tables");
  for (const auto& c : s.ev.cycles) k += "|cycle:" + c;
  for (const auto& b : s.ev.braking) k += "|braking:" + b;
  if (s.pipeline != "ev") k += "|tune_on:" + s.ems.tune_on;  // (the [set] overrides are in the inputs hash)
  return sha256_hex(k);
}

json to_json(const StudyCase& c, const std::string& key, const CaseResult& r) {
  json j;
  j["case"] = c.index;
  j["label"] = c.label();
  j["key"] = key;
  json m = json::array();
  for (const auto& x : r.metrics) m.push_back({{"name", x.name}, {"unit", x.unit}, {"description", x.description}, {"value", x.value}});
  j["metrics"] = m;
  return j;
}

CaseResult result_from_json(const json& j) {
  CaseResult r;
  for (const auto& m : j.at("metrics"))
    r.metrics.push_back({m.at("name").get<std::string>(), m.at("unit").get<std::string>(),
                         m.at("description").get<std::string>(), m.at("value").get<double>()});
  return r;
}

// A journal entry if it exists, parses, and matches `key`; else nothing (the
// case runs again).
std::optional<CaseResult> read_entry(const fs::path& file, const std::string& key) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return std::nullopt;
  try {
    const json j = json::parse(read_file(file));
    if (j.at("key").get<std::string>() != key) return std::nullopt;
    return result_from_json(j);
  } catch (const std::exception&) {
    return std::nullopt;  // unreadable (should not happen: entries are written atomically)
  }
}

// Unit of a config key, from calforge's naming convention (unit last).
std::string unit_of_key(const std::string& key) {
  static const std::map<std::string, std::string> units{
      {"kg", "kg"}, {"A", "A"}, {"V", "V"}, {"pct", "%"}, {"rpm", "rpm"}, {"Nm", "N*m"}, {"kW", "kW"}, {"W", "W"},
      {"m", "m"}, {"s", "s"}, {"mps", "m/s"}, {"kmh", "km/h"}, {"ohm", "ohm"}, {"Ah", "A*h"}, {"C", "degC"},
      {"m2", "m^2"}, {"Nm2", "N*m^2"}, {"rad", "rad"}, {"deg", "deg"}, {"g", "g"}};
  const auto us = key.rfind('_');
  if (us == std::string::npos) return "-";
  const auto it = units.find(key.substr(us + 1));
  return it == units.end() ? "-" : it->second;
}

std::string column_name(const std::string& key) {
  std::string r;
  for (char ch : key) r += (ch == '.') ? '_' : ch;
  return r;
}

double as_number(const config::OverrideValue& v, const StudyParameter& p) {
  if (const auto* b = std::get_if<bool>(&v)) return *b ? 1.0 : 0.0;
  if (const auto* i = std::get_if<long long>(&v)) return static_cast<double>(*i);
  if (const auto* d = std::get_if<double>(&v)) return *d;
  // Strings: the index of the level.
  for (std::size_t k = 0; k < p.values.size(); ++k)
    if (p.values[k] == v) return static_cast<double>(k);
  return 0.0;
}

TableSet cases_table(const StudySpec& spec, const std::vector<StudyCase>& cases, const std::vector<CaseResult>& results) {
  TableSet t;
  t.name = "cases";
  t.description = "study " + spec.file.filename().generic_string() + (spec.description.empty() ? "" : ": " + spec.description) +
                  "; one row per case, varied parameters then metrics";
  t.provenance = make_provenance(spec.file, {{"base", spec.base}});
  t.provenance.settings["study.pipeline"] = spec.pipeline;
  t.provenance.settings["study.combine"] = spec.combine;
  if (spec.pipeline == "ev") t.provenance.settings["study.ev.regen_method"] = spec.ev.regen_method;
  if (spec.pipeline == "ems_tune") t.provenance.settings["study.ems.tune_on"] = spec.ems.tune_on;
  for (const auto& f : spec.fixed) t.provenance.settings["study.set." + f.key] = config::render_override(f.value);
  TableAxis axis{"case_id", "-", "case index in expansion order (product: last parameter fastest)", {}};
  for (const auto& c : cases) axis.breakpoints.push_back(static_cast<double>(c.index));
  for (std::size_t k = 0; k < spec.parameters.size(); ++k) {
    const StudyParameter& p = spec.parameters[k];
    Table col{column_name(p.key), unit_of_key(p.key), "varied config key " + p.key, {axis}, {}, {}};
    col.attributes["role"] = "parameter";
    col.attributes["key"] = p.key;
    if (std::holds_alternative<std::string>(p.values.front())) {
      std::string levels;
      for (const auto& v : p.values) levels += (levels.empty() ? "" : ", ") + config::render_override(v);
      col.attributes["levels"] = levels;
      col.description += " (index into levels)";
    }
    for (const auto& c : cases) col.values.push_back(as_number(c.overrides[k].value, p));
    t.tables.push_back(std::move(col));
  }
  const auto& first = results.front().metrics;
  for (std::size_t m = 0; m < first.size(); ++m) {
    Table col{first[m].name, first[m].unit, first[m].description, {axis}, {}, {}};
    col.attributes["role"] = "metric";
    for (const auto& r : results) col.values.push_back(r.metrics.at(m).value);
    t.tables.push_back(std::move(col));
  }
  return t;
}

std::string cases_csv(const TableSet& t) {
  std::string s = "# " + t.description + "\n# units:";
  s += " case_id [-]";
  for (const auto& col : t.tables) s += ", " + col.name + " [" + col.unit + "]";
  s += "\ncase_id";
  for (const auto& col : t.tables) s += "," + col.name;
  s += "\n";
  const auto& ids = t.tables.front().axes.front().breakpoints;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    s += num(ids[i], 17);
    for (const auto& col : t.tables) s += "," + num(col.values[i], 17);
    s += "\n";
  }
  return s;
}

// ---- the phases of a study (the same with threads and under MPI) ------------

// Checks cases[i] for every i in `which` on `jobs` threads; fills keys[i] or
// problems[i] (per case: the report comes out in case order).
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

std::vector<Problem> flatten(const std::vector<std::vector<Problem>>& problems) {
  std::vector<Problem> list;
  for (const auto& v : problems) list.insert(list.end(), v.begin(), v.end());
  return list;
}

// Resume: the cases without a matching journal entry (results[i] filled for the others).
std::vector<std::size_t> pending_cases(const StudySpec& spec, const std::vector<std::string>& keys, const fs::path& journal,
                                       std::vector<std::optional<CaseResult>>& results) {
  std::vector<std::size_t> pending;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    results[i] = read_entry(journal_json(journal, i), keys[i]);
    if (results[i] && spec.keep_tables && !fs::exists(journal_h5(journal, i))) results[i].reset();
    if (!results[i]) pending.push_back(i);
  }
  return pending;
}

// Journals one finished case: its tables first (if kept), then the JSON entry
// that marks it done. Both atomic: a kill leaves the old state or the new one.
// The JSON entry alone (rank 0 also writes it for a case a worker rank ran,
// after that rank's table bytes).
void journal_entry(const fs::path& journal, const StudyCase& c, const std::string& key, const CaseResult& r) {
  write_file_atomic(journal_json(journal, c.index), to_json(c, key, r).dump(1) + "\n");
}
void journal_case(const fs::path& journal, const StudyCase& c, const std::string& key, CaseResult& r) {
  if (r.tables) {
    r.tables->name = case_file_stem(c.index);
    write_h5(journal_h5(journal, c.index), *r.tables);
    r.tables.reset();
  }
  journal_entry(journal, c, key, r);
}

// The cases table (+ each case's tables), from the journal's results.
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
    for (std::size_t i = 0; i < cases.size(); ++i)
      sets.push_back(read_h5_single(journal_h5(out.journal, i)));
  write_h5(out.h5, sets);
  write_file_atomic(out.csv, cases_csv(table));
  if (o.remove_journal) fs::remove_all(out.journal);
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
    if (auto list = flatten(problems); !list.empty()) throw UserError(list);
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

// ---- MPI: cases spread over the ranks --------------------------------------
//
// Scheduling is dynamic, by request and reply: rank 0 holds the list of
// pending cases and hands out one case per request, in case order. Every
// rank computes, rank 0 included: its `--jobs` threads take cases from the
// same list directly, while its main thread serves the other ranks. A worker
// rank keeps jobs + 1 requests out (one case queued ahead per rank, so it
// never waits for a reply between cases) and sends each result back with its
// next request. Only rank 0 writes: the journal entries (its own cases and
// the ones received) and the outputs, exactly as the threaded run does, so
// the files are byte-identical and resume works the same way. A worker rank
// writes nothing but a private temporary file when the spec keeps tables
// (the HDF5 bytes of one case, sent to rank 0 and deleted).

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
      CaseResult r = result_from_json(j);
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
          json j = to_json(cases[i], "", r);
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
      list = flatten(problems);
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

}  // namespace

StudyOutcome run_study(const StudySpec& spec, const StudyRunOptions& o) {
  if (o.mpi != nullptr && o.mpi->size() > 1) return run_study_mpi(spec, o);
  return run_study_threads(spec, o);
}

}  // namespace cf
