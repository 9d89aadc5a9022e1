// What the tests that run the programs share: a shell, the programs' paths, scratch folders, and
// a run in the background whose output a test watches.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

namespace swarmform::test {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

struct Result {
  int code;
  std::string output;  // stdout and stderr
};

inline Result shell(const std::string& cmd) {
  FILE* pipe = popen((cmd + " 2>&1").c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

inline std::string cli() { return SWARMFORM_CLI; }
inline std::string bin(const std::string& program) {
  return fs::path(SWARMFORM_CLI).parent_path() / program;
}
inline std::string scenario(const std::string& name) {
  return std::string(SWARMFORM_SOURCE_DIR) + "/scenarios/" + name;
}

inline fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("swarmform_dist_" + name);
  fs::remove_all(dir);
  return dir;
}

inline std::string read(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

inline int processes_on_domain(int domain) {
  // The bracket keeps pgrep from matching the shell that runs it.
  return std::stoi(
      shell("pgrep -fc -- '--domai[n] " + std::to_string(domain) + " ' || true").output);
}

// `swarmform ARGS` in the background; its output goes to a file the test watches.
struct Background {
  pid_t pid = 0;
  fs::path log;
  Background(const std::string& args, const fs::path& dir) : log(dir / "run.log") {
    fs::create_directories(dir);
    pid = fork();
    if (pid == 0) {
      const std::string cmd = cli() + " " + args + " > " + log.string() + " 2>&1";
      execl("/bin/sh", "sh", "-c", ("exec " + cmd).c_str(), nullptr);
      _exit(127);
    }
  }
  bool says(const std::string& text) const { return read(log).find(text) != std::string::npos; }
  // Waits for the run to end; its exit code, or -1 after `limit`.
  int wait_exit(std::chrono::seconds limit) {
    const auto end = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < end) {
      int status = 0;
      if (waitpid(pid, &status, WNOHANG) == pid) {
        pid = 0;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(20ms);
    }
    return -1;
  }
  ~Background() {
    if (pid > 0) {
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
    }
  }
};

}  // namespace swarmform::test
