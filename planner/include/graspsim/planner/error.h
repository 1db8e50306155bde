// Error types. Bad input throws InputError with a message that names the input
// and quotes the offending value; internal bugs abort through GS_CHECK.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace gs {

// bad user input: a file, a value, an option. what() names the input and the problem.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace gs

// internal invariant: a failure is a bug in graspsim, not bad input
#define GS_CHECK(cond)                                                          \
  do {                                                                          \
    if (!(cond)) {                                                              \
      std::fprintf(stderr, "graspsim internal error: %s (%s:%d)\n", #cond,      \
                   __FILE__, __LINE__);                                         \
      std::abort();                                                             \
    }                                                                           \
  } while (0)
