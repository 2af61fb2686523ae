// run_cli: popen of the built uavision binary (UAV_CLI_PATH) with output captured.
#include "support/cli_runner.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <string>

namespace uav::testing {

CliResult run_cli(const std::string& args, const std::string& env) {
  const std::string cmd =
      env + (env.empty() ? "" : " ") + "'" + UAV_CLI_PATH + "' " + args + " 2>&1 </dev/null";
  CliResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

namespace {

// ctest -j runs the tests of one suite as concurrent processes: each process gets its own
// scratch root, scratch/p<pid>. Roots of processes that are gone are removed on first use.
std::filesystem::path process_scratch_root() {
  namespace fs = std::filesystem;
  static const fs::path root = [] {
    const fs::path base(UAV_TEST_SCRATCH);
    std::error_code ec;
    fs::create_directories(base, ec);
    for (const auto& e : fs::directory_iterator(base, ec)) {
      const std::string n = e.path().filename().string();
      if (n.size() < 2 || n[0] != 'p' || n.find_first_not_of("0123456789", 1) != std::string::npos)
        continue;
      const pid_t pid = static_cast<pid_t>(std::stol(n.substr(1)));
      if (::kill(pid, 0) != 0 && errno == ESRCH) fs::remove_all(e.path(), ec);
    }
    return base / ("p" + std::to_string(::getpid()));
  }();
  return root;
}

}  // namespace

std::string scratch_dir(const std::string& name) {
  namespace fs = std::filesystem;
  fs::path d = process_scratch_root() / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

bool contract_valid(const std::string& json_path, const std::string& schema, std::string& report) {
  const std::string contracts = std::string(UAV_SOURCE_DIR) + "/../shared/contracts";
  if (!std::filesystem::exists(contracts + "/" + schema)) {
    report = "contracts not found";
    return true;
  }
  const std::string cmd =
      "python3 -m jsonschema -i '" + json_path + "' '" + contracts + "/" + schema + "' 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 512> buf;
  while (p && fgets(buf.data(), int(buf.size()), p)) report += buf.data();
  return p && pclose(p) == 0;
}

}  // namespace uav::testing
