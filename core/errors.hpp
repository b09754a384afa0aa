#pragma once
// The three error lanes (CONVENTIONS.md): bad input, programmer errors, failed calls.
// These types are shared by every module; mpi/error_policy.hpp turns them into exit statuses
// that every rank of the job agrees on.
#include <stdexcept>
#include <string>
#include <string_view>

namespace cl {

inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;
inline constexpr int kExitBadInput = 2;

// Lane 1: bad input (config, files, sizes, command line). Exit status 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
  // "file:line:column: key: message"; line/column <= 0 and an empty key are left out.
  static InputError at(std::string_view file, int line, int column, std::string_view key,
                       std::string_view message);
};

// Lanes 2 and 3: a broken invariant or a failed MPI/GL call. Exit status 1.
class InternalError : public std::runtime_error {
 public:
  explicit InternalError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace cl
