// The project's version and the commit it was built from.
#pragma once

namespace fullcycle::lib {

inline constexpr const char* kVersion = FULLCYCLE_VERSION;
// The commit of the source tree at build time (git describe --always --dirty), or "unknown";
// defined in a source generated on every build (cmake/GitCommit.cmake).
const char* GitCommit();

}  // namespace fullcycle::lib
