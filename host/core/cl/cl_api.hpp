// The one place that includes the OpenCL C++ bindings, with the version macros uavision uses.
#pragma once
#define CL_HPP_ENABLE_EXCEPTIONS
#define CL_HPP_TARGET_OPENCL_VERSION 120
#define CL_HPP_MINIMUM_OPENCL_VERSION 120
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wignored-attributes"
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
#endif
#include <CL/opencl.hpp>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

#include <string>

namespace uav::cl_detail {

/// "CL_OUT_OF_RESOURCES" for -5 and so on; "CL error <n>" for codes it does not know.
std::string error_name(cl_int code);

}  // namespace uav::cl_detail
