// uav::version(), from the CMake project version.
#include "uav/version.hpp"

namespace uav {

const char* version() noexcept {
  return UAV_VERSION;
}

}  // namespace uav
