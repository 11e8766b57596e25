#pragma once
// Starting other programs. The one place boomsph runs a child process: ffmpeg and the plot
// script for a run's pictures, Chromium in the tests, and boomsph itself for each run of a sweep.
#include <string>
#include <vector>

namespace boomsph {

/// Full path of an executable found on PATH, or "" if there is none.
std::string find_on_path(const std::string& name);

/// Run a program (argv[0] is looked up on PATH unless it holds a '/') with its standard
/// output and error appended to log_path ("" for /dev/null), and wait for it. Returns its exit
/// status, or -1 if it could not be started, or 124 if it ran longer than timeout_s (then it is
/// killed).
int run_program(const std::vector<std::string>& argv, const std::string& log_path, double timeout_s);

/// Start args[0] (a full path) without waiting: standard error to log (appended to when
/// `append`, so a resumed run keeps the messages of its earlier part), standard output to
/// /dev/null. Returns the child's pid, or -1.
int spawn_logged(const std::vector<std::string>& args, const std::string& log, bool append);

}  // namespace boomsph
