#pragma once
// Shell words and scripts: the one place a command line is quoted for
// /bin/sh (plot and report scripts, Slurm scripts, commands echoed to a log).

#include <string>

namespace diefill::pipeline {

// `word` as one /bin/sh word: unchanged when it holds only characters the
// shell takes literally, else in single quotes (a ' inside written '\'').
std::string shell_word(const std::string& word);

// A shell command's end, from std::system.
struct ScriptResult {
  int exit = 0;              // the exit status; 1 when it could not run or ended by a signal
  bool interrupted = false;  // ended by SIGINT or SIGTERM, or exited 130
};
// Runs `command` with /bin/sh. std::system ignores SIGINT in this process while
// the script runs, so a Ctrl-C stops only the script: the caller reads it from
// `interrupted`.
ScriptResult run_script(const std::string& command);

}  // namespace diefill::pipeline
