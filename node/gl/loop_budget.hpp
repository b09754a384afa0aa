#pragma once
// The loop budget of the volume kernels (shaders/common/loop_budget.glsl): the lane iterations an
// invocation may start new work within on the current context, so that no SIMD vector of
// invocations reaches the driver's loop limit.
#include <string_view>

namespace cl::gl {

// Iterations of all loops together after which llvmpipe ends every loop of an invocation
// (gallivm's LP_MAX_TGSI_LOOP_ITERATIONS).
inline constexpr int kLlvmpipeLoopLimit = 65535;

// The budget for a renderer string: on llvmpipe ("llvmpipe (LLVM 15.0.6, 256 bits)") half the
// limit shared by the vector's lanes (32-bit lanes of its width; 8 where the string does not say),
// the other half left for the piece of work each lane has begun when its budget runs out; on any
// other renderer 2³¹ − 1.
[[nodiscard]] int loopBudgetFor(std::string_view renderer);

// The budget of the current context (its GL_RENDERER).
[[nodiscard]] int loopBudget();

// Sets loop_budget.glsl's uniform of the current program: `budget` and the sentinel's 2.
void setLoopBudget(int budget);

}  // namespace cl::gl
