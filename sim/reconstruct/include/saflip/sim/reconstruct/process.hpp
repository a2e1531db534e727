#pragma once
// Runs an external program (COLMAP's stages) with its output captured line by line into a log
// file, so a long stage shows progress and a failed one leaves its full output behind.
//
// Host code: allocates; fork + exec; one thread.

#include <functional>
#include <string>
#include <vector>

namespace saflip::sim {

struct ProcessResult {
  bool started = false;
  int exit_code = -1;  // the program's exit status; -1 when it was killed by a signal
  int signal = 0;
};

/// Runs argv[0] (looked up on PATH) with `argv`, stdin from /dev/null, stdout and stderr appended
/// to `log_path`; each output line is also passed to `on_line` (may be empty). Blocks until it
/// exits. `started` is false (with `error`) when the log cannot be written or exec fails.
ProcessResult run_process(const std::vector<std::string>& argv, const std::string& log_path,
                          const std::function<void(const std::string&)>& on_line, std::string& error);

}  // namespace saflip::sim
