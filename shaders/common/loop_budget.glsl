// The driver's loop limit, kept by the volume kernels. Mesa's llvmpipe (gallivm's loop limiter)
// ends every loop of an invocation — of one SIMD vector of invocations, all its loops together —
// once 65 535 iterations have run, silently, with whatever state the loops had: a pixel's batch
// of paths, or one long path, would be cut short. So the kernels count their own loop iterations
// (nLoop, ticked in every loop body whose count depends on the data), start no new piece of work
// once the lane's count passes loopBudget.x (the host sets it so that all lanes of a vector
// together stay below the limit: a vector's iterations are at most the sum of its lanes'), and
// leave the rest to a later dispatch; a GPU has no such limit and gets a budget of 2³¹ − 1.
// loopLimitReached(), a loop of loopBudget.y (2) iterations, tells whether the limit was reached
// anyway: it then runs once.
layout(location = 15) uniform ivec2 loopBudget;

uint nLoop = 0u;

bool loopBudgetLeft() { return nLoop < uint(loopBudget.x); }

bool loopLimitReached() {
  int k = 0;
  for (; k < loopBudget.y; ++k) {
  }
  return k < loopBudget.y;
}
