#pragma once
// CHECK-style macros for programmer errors (lane 2): they print both operand values and throw
// InternalError, which the executable turns into an abort of every rank.
#include <sstream>
#include <string>

#include "core/errors.hpp"

namespace cl::detail {

[[noreturn]] void checkFailed(const char* file, int line, const std::string& what);

template <class A, class B>
[[noreturn]] void checkOpFailed(const char* file, int line, const char* expr, const A& a,
                                const B& b) {
  std::ostringstream os;
  os << "CHECK failed: " << expr << " (" << a << " vs " << b << ")";
  checkFailed(file, line, os.str());
}

}  // namespace cl::detail

#define CL_CHECK(cond)                                                                  \
  do {                                                                                  \
    if (!(cond)) ::cl::detail::checkFailed(__FILE__, __LINE__, "CHECK failed: " #cond); \
  } while (0)

#define CL_CHECK_OP(a, op, b)                                                                     \
  do {                                                                                            \
    const auto& cl_check_a = (a);                                                                 \
    const auto& cl_check_b = (b);                                                                 \
    if (!(cl_check_a op cl_check_b))                                                              \
      ::cl::detail::checkOpFailed(__FILE__, __LINE__, #a " " #op " " #b, cl_check_a, cl_check_b); \
  } while (0)

#define CL_CHECK_EQ(a, b) CL_CHECK_OP(a, ==, b)
#define CL_CHECK_NE(a, b) CL_CHECK_OP(a, !=, b)
#define CL_CHECK_LT(a, b) CL_CHECK_OP(a, <, b)
#define CL_CHECK_LE(a, b) CL_CHECK_OP(a, <=, b)
#define CL_CHECK_GE(a, b) CL_CHECK_OP(a, >=, b)
