#include "pipeline/shell.hpp"

#include <sys/wait.h>

#include <csignal>
#include <cstdlib>

namespace diefill::pipeline {

std::string shell_word(const std::string& word) {
  const bool plain = !word.empty() && word.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                                             "0123456789_./=:,+@%-") == std::string::npos;
  if (plain) return word;
  std::string quoted = "'";
  for (const char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

ScriptResult run_script(const std::string& command) {
  const int status = std::system(command.c_str());
  ScriptResult result;
  result.interrupted = (WIFSIGNALED(status) && (WTERMSIG(status) == SIGINT || WTERMSIG(status) == SIGTERM)) ||
                       (WIFEXITED(status) && WEXITSTATUS(status) == 130);
  result.exit = status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : 1;
  return result;
}

}  // namespace diefill::pipeline
