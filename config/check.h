#pragma once
// QUADLOOP_CHECK(cond, message): an always-on check for programmer errors (the third error tier of
// docs/ARCHITECTURE.md, like Drake's DRAKE_DEMAND). Bad user input throws a typed error naming
// file, key, value and what is allowed; an expected outcome (no path, a crash) is a returned
// value; a broken invariant of the code itself is a bug, reported here with its place and the
// failed condition, and the process aborts (no unwinding through half-updated state). Kept in
// Release builds: a check that vanishes where results are made protects nothing. Header-only and
// dependency-free, beside config/param.h, so that planner/ and controller/ (Eigen alone) use it.
#include <cstdio>
#include <cstdlib>

namespace quadloop::detail {

[[noreturn]] inline void CheckFailed(const char* condition, const char* message, const char* file,
                                     int line) {
  std::fprintf(stderr, "quadloop: internal error at %s:%d: check '%s' failed: %s\n", file, line,
               condition, message);
  std::fflush(stderr);
  std::abort();
}

}  // namespace quadloop::detail

#define QUADLOOP_CHECK(condition, message)                                        \
  do {                                                                            \
    if (!(condition)) {                                                           \
      ::quadloop::detail::CheckFailed(#condition, (message), __FILE__, __LINE__); \
    }                                                                             \
  } while (false)
