// The project's version and the commit it was built from.
#pragma once

namespace fullcycle::lib {

inline constexpr const char* kVersion = FULLCYCLE_VERSION;
inline constexpr const char* kGitCommit = FULLCYCLE_GIT_COMMIT;

}  // namespace fullcycle::lib
