// Runs the uavision CLI from tests and captures exit code and output.
#pragma once
#include <string>

namespace uav::testing {

struct CliResult {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr together
};

/// Runs `uavision <args>` through /bin/sh with `env` prefixed (e.g. "UAV_BACKEND=fallback").
CliResult run_cli(const std::string& args, const std::string& env = "");

/// A fresh empty directory under the build tree for one test's outputs, private to this
/// process (scratch/p<pid>/<name>: concurrent ctest processes never share one).
std::string scratch_dir(const std::string& name);

/// Validates the JSON file `json_path` against ../shared/contracts/<schema> with Debian's
/// python3-jsonschema. True when valid, or when the contracts are missing (`report` then says
/// "contracts not found"); false with the validator's report otherwise.
bool contract_valid(const std::string& json_path, const std::string& schema, std::string& report);

}  // namespace uav::testing
