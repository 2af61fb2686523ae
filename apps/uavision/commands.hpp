// Subcommand registration for the uavision CLI: each cmd_*.cpp adds one subcommand.
#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>

#include "uav/runtime.hpp"

namespace uav::cli {

/// The action a parsed subcommand runs; returns the exit code.
using Action = std::function<int()>;

/// --backend / --device / --strict, shared by the subcommands that compute.
struct BackendFlags {
  std::string backend = "auto";
  std::string device;
  bool strict = false;
  void add_to(CLI::App* cmd);
  /// The Runtime these flags ask for (UAV_BACKEND / UAV_OPENCL_DEVICE apply when not given).
  std::unique_ptr<Runtime> make_runtime() const;
};

void add_info(CLI::App& app, Action& action);
void add_box_filter(CLI::App& app, Action& action);
void add_stereo(CLI::App& app, Action& action);
void add_mono(CLI::App& app, Action& action);
void add_synth(CLI::App& app, Action& action);
void add_eval_stereo(CLI::App& app, Action& action);
void add_sequence(CLI::App& app, Action& action);
void add_fly(CLI::App& app, Action& action);

}  // namespace uav::cli
