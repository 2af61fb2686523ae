// uav::Error - the one exception type uavision throws, with a code saying what kind of failure.
#pragma once
#include <stdexcept>
#include <string>

namespace uav {

/// What went wrong. InvalidArgument and Io are the caller's to fix (the CLI exits 2 for
/// InvalidArgument given on the command line, 1 otherwise); OpenCL is a device or driver
/// failure; Unsupported is a request this build or device cannot serve.
enum class ErrorCode { InvalidArgument, Io, OpenCL, Unsupported };

/// Name of an error code ("InvalidArgument", "Io", "OpenCL", "Unsupported").
const char* to_string(ErrorCode code) noexcept;

/// Exception with a code and a message naming the argument, file or call at fault.
class Error : public std::runtime_error {
 public:
  Error(ErrorCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ErrorCode code() const noexcept { return code_; }

 private:
  ErrorCode code_;
};

}  // namespace uav
