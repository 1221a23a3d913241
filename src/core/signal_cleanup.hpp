// What SIGINT (Ctrl-C) and SIGTERM must not leave behind: the temporary files
// being written (TempPath registers them here) and a child process running on
// its own (the report, see core/child_process).
//
// The handler, installed on first use, is async-signal-safe: it unlinks the
// registered temporary files (fixed slots of preformatted paths, no
// allocation) and then
//  - when a child is being waited for: sends SIGINT to the child's process
//    group (its clean stop: Python removes its temporary files) and records
//    the signal (the waiter then ends the command as interrupted, exit 130);
//  - otherwise: restores the default action and re-raises the signal, so the
//    process ends as killed by it (shells report 130 for SIGINT, 143 for SIGTERM).
// kill -9 cannot be handled: its temporary files are removed by the next run
// into the folder (remove_stale_temps in core/atomic_file).
#pragma once

#include <sys/types.h>

#include <filesystem>

namespace cf {

// Registers a temporary file to unlink on SIGINT/SIGTERM; returns its slot
// (-1: no free slot or path too long; the file is then only left for the
// next run's stale cleanup). Installs the handler on first call.
int register_temp_file(const std::filesystem::path& temp);
// Forgets a slot (after the file was renamed or removed). -1 is ignored.
void unregister_temp_file(int slot);

// While `pid` != 0, SIGINT/SIGTERM are forwarded (as SIGINT) to the process
// group `pid` leads instead of ending calforge. set_waited_child(0) ends that.
void set_waited_child(pid_t pid);
// The signal received while a child was waited for (0: none); clears it.
int take_forwarded_signal();

}  // namespace cf
