// FULLCYCLE_DCHECK: debug-build checks that the model's cached values equal a recomputation.
#pragma once

// FULLCYCLE_DCHECK(condition) evaluates `condition` only where FULLCYCLE_DEBUG_CHECKS is defined
// (fullcycle_env's Debug configuration) and calls DcheckFailed when it is false. Elsewhere the
// condition is compiled but unevaluated: no code at all (and the functions only checks call,
// defined under FULLCYCLE_DEBUG_CHECKS, need no definition).
#ifdef FULLCYCLE_DEBUG_CHECKS
#define FULLCYCLE_DCHECK(condition)   \
  ((condition) ? static_cast<void>(0) \
               : ::fullcycle::env::DcheckFailed(#condition, __FILE__, __LINE__))
#else
#define FULLCYCLE_DCHECK(condition) static_cast<void>(sizeof(static_cast<bool>(condition)))
#endif

namespace fullcycle::env {

#ifdef FULLCYCLE_DEBUG_CHECKS
inline constexpr bool kDebugChecks = true;
#else
inline constexpr bool kDebugChecks = false;
#endif

// What a failed FULLCYCLE_DCHECK calls, with the condition's text and where it is.
using DcheckHandler = void (*)(const char* condition, const char* file, int line);

// Installs `handler` (null: the default, which prints the failed check and aborts) and returns
// the one it replaces. For tests that make a cache inconsistent on purpose.
DcheckHandler SetDcheckHandler(DcheckHandler handler);

// Calls the installed handler: FULLCYCLE_DCHECK's failure path.
[[gnu::cold]] void DcheckFailed(const char* condition, const char* file, int line);

// a == b, or both NaN: a recomputation of a NaN gives a NaN, which compares unequal to itself.
inline bool EqualOrBothNan(double a, double b) { return a == b || (a != a && b != b); }

namespace testing {
// The friend of the classes whose caches FULLCYCLE_DCHECK verifies; only their test defines it,
// to make a cache inconsistent on purpose.
struct DcheckAccess;
}  // namespace testing

}  // namespace fullcycle::env
