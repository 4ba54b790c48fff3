#include "tests/test_support.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace asmv::testing {
namespace fs = std::filesystem;

namespace {
std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string ShellQuote(const std::string& arg) {
  std::string quoted = "'";
  for (char c : arg) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  return quoted + "'";
}

struct TempDirs {
  std::vector<fs::path> dirs;
  ~TempDirs() {
    std::error_code ignored;
    for (const auto& d : dirs) fs::remove_all(d, ignored);
  }
};
TempDirs& AllTempDirs() {
  static TempDirs dirs;
  return dirs;
}
}  // namespace

std::string SourceDir() { return ASMV_SOURCE_DIR; }

std::string SharedDataDir() {
  const fs::path data = fs::path(ASMV_SOURCE_DIR).parent_path() / "shared" / "data";
  return fs::is_directory(data) ? data.string() : std::string();
}

bool SharedDataRequired() {
  const char* value = std::getenv("ASMV_REQUIRE_SHARED_DATA");
  return value != nullptr && std::string(value) != "0" && std::string(value) != "";
}

int CountMatches(const std::string& text, const std::string& pattern) {
  const std::regex expression(pattern);
  return static_cast<int>(std::distance(std::sregex_iterator(text.begin(), text.end(), expression),
                                        std::sregex_iterator()));
}

std::string FindProgram(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    if (dir.empty()) continue;
    const fs::path candidate = fs::path(dir) / name;
    if (access(candidate.c_str(), X_OK) == 0 && fs::is_regular_file(candidate))
      return candidate.string();
  }
  return "";
}

std::string MakeTempDir() {
  std::string pattern = (fs::temp_directory_path() / "asmv-test-XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr) std::abort();
  AllTempDirs().dirs.push_back(pattern);
  return pattern;
}

std::string WriteFile(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string ReadFile(const std::string& path) { return ReadAll(path); }

std::string CommandCacheDir() {
  static const std::string dir = MakeTempDir();
  return dir;
}

std::string AsmvBinary() { return ASMV_BINARY; }

CommandResult RunProgram(const std::string& program, const std::vector<std::string>& args,
                         const CommandEnvironment& environment) {
  const std::string dir = MakeTempDir();
  std::string command = "env";
  for (const std::string& name : environment.unset) command += " -u " + ShellQuote(name);
  for (const auto& [name, value] : environment.set) command += " " + ShellQuote(name + "=" + value);
  command += " " + ShellQuote(program);
  for (const auto& a : args) command += " " + ShellQuote(a);
  command += " >" + ShellQuote(dir + "/out") + " 2>" + ShellQuote(dir + "/err") + " </dev/null";
  const int status = std::system(command.c_str());
  CommandResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = ReadAll(dir + "/out");
  result.err = ReadAll(dir + "/err");
  return result;
}

CommandResult RunAsmv(const std::vector<std::string>& args, const CommandEnvironment& environment) {
  bool names_cache = false;
  for (const std::string& name : environment.unset) names_cache |= name == "ASMV_CACHE_DIR";
  for (const auto& [name, value] : environment.set) names_cache |= name == "ASMV_CACHE_DIR";
  CommandEnvironment with_cache = environment;
  if (!names_cache) with_cache.set.emplace_back("ASMV_CACHE_DIR", CommandCacheDir());
  return RunProgram(ASMV_BINARY, args, with_cache);
}

int StartAsmv(const std::vector<std::string>& args, const CommandEnvironment& environment) {
  const std::string cache = CommandCacheDir();
  std::vector<std::string> argv_text = {ASMV_BINARY};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    setenv("ASMV_CACHE_DIR", cache.c_str(), 1);
    for (const std::string& name : environment.unset) unsetenv(name.c_str());
    for (const auto& [name, value] : environment.set) setenv(name.c_str(), value.c_str(), 1);
    const int null = open("/dev/null", O_RDWR);
    dup2(null, STDIN_FILENO);
    dup2(null, STDOUT_FILENO);
    dup2(null, STDERR_FILENO);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

}  // namespace asmv::testing
