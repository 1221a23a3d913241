// Running a helper program (the report's python3) as a child that stops with
// calforge: fork + exec, not std::system (which ignores SIGINT in the parent,
// so Ctrl-C was lost and the job ended with exit 0).
//  - The child leads its own process group; SIGINT/SIGTERM to calforge are
//    forwarded to that group as SIGINT (core/signal_cleanup), so a Ctrl-C
//    stops both, each cleaning up after itself.
//  - The child gets SIGINT when calforge dies, even by kill -9
//    (PR_SET_PDEATHSIG): it never keeps writing on its own.
#pragma once

#include <string>
#include <vector>

namespace cf {

struct ChildResult {
  int exit_code = -1;   // the child's exit status; -1 if it did not exit normally
  int term_signal = 0;  // the signal that ended the child, if one did
  int interrupted = 0;  // SIGINT/SIGTERM that calforge received meanwhile (0: none)
};

// Runs argv[0] (searched on PATH) with argv and waits for it. `quiet`: its
// stdout and stderr go to /dev/null. Throws std::runtime_error if it cannot
// fork; a program that cannot be started exits 127.
ChildResult run_child(const std::vector<std::string>& argv, bool quiet);

}  // namespace cf
