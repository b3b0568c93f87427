// headless_browser.cpp — posix_spawn of chromium with a deadline.
#include "server/experiment/headless_browser.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

extern char** environ;

namespace graspd {
namespace fs = std::filesystem;

std::string find_chromium() {
  if (const char* path = std::getenv("GRASPD_CHROMIUM"); path && *path)
    return access(path, X_OK) == 0 ? path : "";
  const char* path_env = std::getenv("PATH");
  std::stringstream dirs(path_env ? path_env : "/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');)
    for (const char* name : {"chromium", "chromium-browser"}) {
      const std::string candidate = dir + "/" + name;
      if (access(candidate.c_str(), X_OK) == 0) return candidate;
    }
  return "";
}

namespace {

// Runs chromium with `extra` arguments and `url`; its stdout goes to `stdout_path`.
BrowserResult run_chromium(const std::vector<std::string>& extra, const std::string& file,
                           const std::string& stdout_path, double timeout_s) {
  BrowserResult result;
  const std::string browser = find_chromium();
  if (browser.empty()) {
    result.error = "no chromium found (install Debian's chromium, or set GRASPD_CHROMIUM)";
    return result;
  }
  std::string profile_template = (fs::temp_directory_path() / "graspd-chromium-XXXXXX").string();
  if (!mkdtemp(profile_template.data())) {
    result.error = "cannot create a browser profile directory";
    return result;
  }
  const std::string profile = profile_template;
  std::vector<std::string> args{browser,
                                "--headless",
                                "--no-sandbox",
                                "--disable-gpu",
                                "--enable-unsafe-swiftshader",
                                "--use-angle=swiftshader",
                                "--no-first-run",
                                "--hide-scrollbars",
                                "--user-data-dir=" + profile};
  args.insert(args.end(), extra.begin(), extra.end());
  args.push_back("file://" + fs::absolute(file).string());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, stdout_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);  // its own group: kill them all
  pid_t pid = -1;
  const int spawned =
      posix_spawn(&pid, browser.c_str(), &actions, &attributes, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  if (spawned != 0) {
    fs::remove_all(profile);
    result.error = "cannot start " + browser;
    return result;
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  bool exited = false;
  while (!exited && std::chrono::steady_clock::now() < deadline) {
    exited = waitpid(pid, &status, WNOHANG) == pid;
    if (!exited) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (!exited) {
    kill(-pid, SIGKILL);
    waitpid(pid, &status, 0);
  }
  std::error_code ignored;
  fs::remove_all(profile, ignored);
  if (!exited)
    result.error = "chromium did not finish within " + std::to_string(int(timeout_s)) + " s";
  else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    result.error = "chromium failed (status " + std::to_string(status) + ")";
  else
    result.ok = true;
  return result;
}

}  // namespace

BrowserResult screenshot(const std::string& file, const std::string& png, int width, int height,
                         int budget_ms, double timeout_s) {
  BrowserResult result =
      run_chromium({"--screenshot=" + fs::absolute(png).string(),
                    "--window-size=" + std::to_string(width) + "," + std::to_string(height),
                    "--virtual-time-budget=" + std::to_string(budget_ms)},
                   file, "/dev/null", timeout_s);
  if (result.ok && !fs::exists(png)) {
    result.ok = false;
    result.error = "chromium wrote no screenshot";
  }
  return result;
}

BrowserResult dump_dom(const std::string& file, int budget_ms, double timeout_s) {
  const std::string out =
      (fs::temp_directory_path() / ("graspd-dom-" + std::to_string(getpid()) + "-" +
                                    std::to_string(std::hash<std::string>{}(file)) + ".html"))
          .string();
  BrowserResult result = run_chromium({"--dump-dom", "--window-size=1300,1000",
                                       "--virtual-time-budget=" + std::to_string(budget_ms)},
                                      file, out, timeout_s);
  std::ifstream in(out, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  result.dom = text.str();
  std::error_code ignored;
  fs::remove(out, ignored);
  return result;
}

}  // namespace graspd
