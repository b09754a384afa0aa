#pragma once
// The error lanes (docs/design.md, errors), shared by every module; mpi/error_policy.hpp turns them
// into exit statuses that every rank of the job agrees on:
//  - input: the user's config, files, sizes or command line are wrong — exit status 2;
//  - environment: the machine lacks what the job needs (no EGL platform, no OpenGL 4.5, no node
//    shared memory, no image writer) — exit status 3;
//  - internal: a broken invariant (CL_CHECK) or a failed MPI/GL call — exit status 1.
#include <stdexcept>
#include <string>
#include <string_view>

namespace cl {

inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitEnvironment = 3;

// Lane 1: bad input (config, files, sizes, command line). Exit status 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
  // "file:line:column: key: message"; line/column <= 0 and an empty key are left out.
  static InputError at(std::string_view file, int line, int column, std::string_view key,
                       std::string_view message);
};

// The machine cannot run the job as configured: nothing the input could fix, nothing broken in
// the program. Exit status 3.
class EnvironmentError : public std::runtime_error {
 public:
  explicit EnvironmentError(const std::string& message) : std::runtime_error(message) {}
};

// A broken invariant or a failed MPI/GL call. Exit status 1.
class InternalError : public std::runtime_error {
 public:
  explicit InternalError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace cl
