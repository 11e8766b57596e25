#pragma once
// The command's exit statuses (README "Exit statuses") and the one place that turns an error
// into its message and status.
#include <csignal>
#include <functional>

namespace boomsph {

enum ExitStatus : int {
  kExitOk = 0,
  kExitBadInput = 2,   // a case file or option is wrong: the message names the file, line and key
  kExitUnstable = 3,   // the run went unstable: the message names the step, time and particle
  kExitFile = 4,       // a file problem (missing, unreadable, unwritable), or out of memory
  kExitInternal = 5,   // a bug: anything else
  kExitSigint = 130,   // stopped by Ctrl-C (a checkpoint was written)
  kExitSigterm = 143,  // stopped by SIGTERM (a checkpoint was written)
};

/// The exit status of a stop by signal sig.
inline int exit_status_of_signal(int sig) { return sig == SIGINT ? kExitSigint : kExitSigterm; }

/// Run f; an exception becomes a message on standard error ("boomsph: error: ...", "boomsph: the
/// run went unstable: ...", "boomsph: file error: ...") and its exit status.
int guarded(const std::function<int()>& f);

}  // namespace boomsph
