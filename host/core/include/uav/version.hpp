// Library version.
#pragma once

namespace uav {

/// "MAJOR.MINOR.PATCH" of the library.
const char* version() noexcept;

}  // namespace uav
