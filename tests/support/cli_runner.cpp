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

namespace uav::testkit {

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

std::string contracts_dir() {
  return std::string(UAV_SOURCE_DIR) + "/contracts";
}

bool contract_valid(const std::string& json_path, const std::string& schema, std::string& report) {
  namespace fs = std::filesystem;
  report.clear();
  const std::string schema_path = contracts_dir() + "/" + schema;
  if (!fs::is_regular_file(schema_path)) {
    report = "schema " + schema_path + " not found: cannot validate " + json_path;
    return false;
  }
  if (!fs::is_regular_file(json_path)) {
    report = "document " + json_path + " not found";
    return false;
  }
  const std::string cmd =
      "python3 -m jsonschema -i '" + json_path + "' '" + schema_path + "' 2>&1 </dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) {
    report = "cannot start the validator (popen failed): " + cmd;
    return false;
  }
  std::array<char, 512> buf;
  std::string out;
  while (fgets(buf.data(), int(buf.size()), p)) out += buf.data();
  const int status = pclose(p);
  if (status == -1 || !WIFEXITED(status)) {
    report = "the validator did not run to its end: " + cmd + "\n" + out;
    return false;
  }
  const int code = WEXITSTATUS(status);
  if (code == 0) {
    report = out;
    return true;
  }
  if (code == 127)
    report = "validator not runnable (python3 not found): " + cmd + "\n" + out;
  else if (out.find("No module named") != std::string::npos)
    report = "validator not installed (python3 -m jsonschema: python3-jsonschema): " + out;
  else
    report = json_path + " does not satisfy " + schema_path + ":\n" + out;
  return false;
}

}  // namespace uav::testkit
