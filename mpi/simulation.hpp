#pragma once
// What a simulated run may skip (scripts/simulate, docs/scale.md). SimGrid's SMPI runs every
// simulated rank in this one process, one after another, and times each rank's computation by
// running it: at thousands of ranks compositing 64 Mpx that is terabytes of memory and hours of
// work. With approximation on (SMPI builds only, `setApproximation(true)` on every rank):
//  - buffers of at least kSharedThreshold bytes are SMPI shared allocations: past their first
//    kPrivateBytes (kept private: the run table of an encoded piece, up to 8192 runs), every rank's
//    buffers map one physical block of the platform's size (smpi/shared-malloc-blocksize), and
//    messages do not copy those parts (pieces of a few hundred KB too: at thousands of ranks the
//    sum of every rank's pieces, private, would not fit);
//  - a compositing kernel over `units` items does not run: it is charged units × its time per item
//    on this machine, measured once per kernel for the whole simulation by running the same
//    kernel on kCalibrationUnits items of private memory (the fastest of five runs), with SMPI's
//    accounting suspended. Not measured in place: on shared buffers the kernels ran up to 50 times
//    slower than on a rank's own memory (docs/scale.md), which a real rank never sees.
// Times hold, pixel values do not. Elsewhere (real MPI, or approximation off) buffers are the
// heap's and `body(0, units)` is called once.
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace cl::mpi {

inline constexpr std::size_t kCalibrationUnits = std::size_t{1} << 22;
inline constexpr std::size_t kPrivateBytes = std::size_t{64} << 10;
inline constexpr std::size_t kSharedThreshold = 2 * kPrivateBytes;

// This machine's monotonic clock in seconds, also under SMPI (where clock_gettime, std::chrono and
// MPI_Wtime give the simulated clock).
[[nodiscard]] double realSeconds();

// Whether this build runs under SMPI.
[[nodiscard]] bool simulated();

// Turns approximation on or off for this rank (SMPI builds; refused elsewhere: InternalError).
void setApproximation(bool on);

// Whether this rank approximates (always false outside SMPI builds).
[[nodiscard]] bool approximating();

// Approximating: charges a kernel over `units` items its measured cost instead of running it (see
// above). `kernel` names the computation and what its time per item depends on (an operator, a
// pixel size); `prepare(n)` sets the same kernel up on n items of memory of its own and returns
// it. Callers run the kernel themselves where `approximating()` is false; calling this then is an
// InternalError.
void chargeCompute(std::string_view kernel, std::size_t units,
                   const std::function<std::function<void()>(std::size_t)>& prepare);

// The kernels charged so far in this simulation and their measured seconds an item (empty
// elsewhere), for a benchmark's report.
[[nodiscard]] std::vector<std::pair<std::string, double>> chargedKernels();

// Large buffers for the compositor's ByteBuffer under SMPI (shared while approximating).
[[nodiscard]] void* allocateBuffer(std::size_t bytes);
void releaseBuffer(void* p, std::size_t bytes) noexcept;

}  // namespace cl::mpi
