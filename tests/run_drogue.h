// Running the built `drogue` binary in end-to-end tests (its path is the compile definition
// DROGUE_EXE, set in tests/CMakeLists.txt).
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

struct CommandRun {
  int exit_code = -1;
  std::string out, err;
};

// Runs `drogue ARGUMENTS` through the shell, capturing stdout, stderr and the exit status.
inline CommandRun RunDrogue(const std::string& arguments) {
  static int count = 0;
  const std::string err_path =
      (std::filesystem::temp_directory_path() /
       ("drogue_cli_test_stderr_" + std::to_string(getpid()) + "_" + std::to_string(count++)))
          .string();
  const std::string command = std::string(DROGUE_EXE) + " " + arguments + " 2>" + err_path;
  CommandRun run;
  std::FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return run;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) {
    run.out.append(buffer, n);
  }
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::stringstream err;
  err << std::ifstream(err_path).rdbuf();
  run.err = err.str();
  std::filesystem::remove(err_path);
  return run;
}
