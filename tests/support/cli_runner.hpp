// Runs the uavision CLI from tests and captures exit code and output.
#pragma once
#include <string>

namespace uav::testkit {

struct CliResult {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr together
};

/// Runs `uavision <args>` through /bin/sh with `env` prefixed (e.g. "UAV_BACKEND=fallback").
CliResult run_cli(const std::string& args, const std::string& env = "");

/// A fresh empty directory under the build tree for one test's outputs, private to this
/// process (scratch/p<pid>/<name>: concurrent ctest processes never share one).
std::string scratch_dir(const std::string& name);

/// The project's JSON Schemas: <source>/contracts (installed under share/uavision/contracts).
std::string contracts_dir();

/// Validates the JSON file `json_path` against contracts/<schema> with `python3 -m jsonschema`.
/// True only when the validator ran and accepted the document. False, with `report` saying
/// which, when the document is invalid, the schema or the document is missing, or the
/// validator cannot run (no python3, no jsonschema module): a check that could not be made
/// never passes.
bool contract_valid(const std::string& json_path, const std::string& schema, std::string& report);

}  // namespace uav::testkit
