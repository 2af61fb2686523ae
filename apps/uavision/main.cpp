// uavision command line: parses the subcommand and maps errors to exit codes: 0 ok; 2 for a
// problem found while parsing the command line (CLI11's errors and the argument checks the
// subcommands' callbacks run during parsing); 1 for anything found later, whatever its kind
// (an unreadable file, a device error, an invalid argument the pipeline meets half-way).
#include <iostream>

#include "commands.hpp"
#include "uav/error.hpp"
#include "uav/version.hpp"

namespace uav::cli {

void BackendFlags::add_to(CLI::App* cmd) {
  cmd->add_option("--backend", backend, "auto | opencl | fallback (default: UAV_BACKEND or auto)")
      ->check(CLI::IsMember({"auto", "opencl", "fallback"}, CLI::ignore_case));
  cmd->add_option("--device", device, "OpenCL device name substring (default: UAV_OPENCL_DEVICE)");
  cmd->add_flag("--strict", strict, "never fall back to the CPU; fail instead");
}

std::unique_ptr<Runtime> BackendFlags::make_runtime() const {
  RuntimeOptions o;
  o.backend = parse_backend(backend);
  o.device = device;
  o.strict = strict;
  return std::make_unique<Runtime>(o);
}

}  // namespace uav::cli

int main(int argc, char** argv) {
  CLI::App app{"uavision - camera-only obstacle detection and avoidance for small UAVs"};
  app.set_version_flag("--version", uav::version());
  app.require_subcommand(1);
  uav::cli::Action action;
  uav::cli::add_info(app, action);
  uav::cli::add_box_filter(app, action);
  uav::cli::add_stereo(app, action);
  uav::cli::add_mono(app, action);
  uav::cli::add_synth(app, action);
  uav::cli::add_eval_stereo(app, action);
  uav::cli::add_sequence(app, action);
  uav::cli::add_fly(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  } catch (const uav::Error& e) {  // an argument check run at parse time
    std::cerr << "uavision: error: " << e.what() << "\n";
    return 2;
  }
  if (!action) return 2;
  try {
    return action();
  } catch (const std::exception& e) {
    std::cerr << "uavision: error: " << e.what() << "\n";
    return 1;
  }
}
