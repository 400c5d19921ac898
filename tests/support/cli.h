// tests/support/cli.h — running the glint executable from tests.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

namespace glint::test {

// Runs `glint <args>` with stdout and stderr into `log`; returns the exit code (-1 if it
// did not exit normally).
inline int run_cli(const std::string& args, const std::string& log) {
  const std::string cmd = std::string("'") + GLINT_CLI_PATH + "' " + args + " > '" + log + "' 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// `path` in single quotes, for a shell command line.
inline std::string shell_quoted(const std::string& path) { return "'" + path + "'"; }

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace glint::test
