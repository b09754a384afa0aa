#include "mpi/simulation.hpp"

#include <mpi.h>
#include <sys/mman.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <new>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/errors.hpp"

namespace cl::mpi {

// Not clock_gettime() nor std::chrono: SMPI replaces clock_gettime for the program (it returns
// simulated time, and ends a benchmarked block); the system call is the machine's.
double realSeconds() {
  timespec t{};
  syscall(SYS_clock_gettime, CLOCK_MONOTONIC, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

#ifdef CLUSTERLIGHT_SMPI

namespace {
// Per simulated rank (SMPI privatizes the program's globals); set once, before any buffer.
bool approximatingNow = false;
}  // namespace

bool simulated() {
  return true;
}

void setApproximation(bool on) {
  approximatingNow = on;
}

// Seconds an item of each kernel takes on this machine, for the whole simulation. The program's
// globals are per simulated rank (SMPI privatizes them); SimGrid's table of shared calls is not,
// so it keeps the table.
using CostTable = std::unordered_map<std::string, double>;

CostTable& costs() {
  constexpr const char* kName = "clusterlight_kernel_costs";
  if (smpi_shared_known_call(kName, "table") != 0)
    return *static_cast<CostTable*>(smpi_shared_get_call(kName, "table"));
  return *static_cast<CostTable*>(smpi_shared_set_call(kName, "table", new CostTable));
}

bool approximating() {
  return approximatingNow;
}

void chargeCompute(std::string_view kernel, std::size_t units,
                   const std::function<std::function<void()>(std::size_t)>& prepare) {
  if (!approximatingNow) throw InternalError("mpi::chargeCompute: not approximating");
  if (units == 0) return;
  smpi_bench_end();  // what ran before is charged; the calibration below is not
  auto [at, fresh] = costs().try_emplace(std::string(kernel), 0.0);
  if (fresh) {
    // On private memory (operator new, not shared buffers), made and freed with approximation off.
    approximatingNow = false;
    {
      const std::function<void()> run = prepare(kCalibrationUnits);
      // The fastest of five: the kernel's own cost, least disturbed by whatever else this
      // machine runs (the median of three was 2–4 times the quiet figure with a second
      // simulation on the other core).
      double fastest = 1e30;
      for (int r = 0; r < 5; ++r) {
        const double t0 = realSeconds();
        run();
        fastest = std::min(fastest, realSeconds() - t0);
      }
      at->second = fastest / static_cast<double>(kCalibrationUnits);
    }
    approximatingNow = true;
  }
  // Time measured here, scaled to the simulated host like any computation SMPI measures.
  smpi_execute(static_cast<double>(units) * at->second);
  smpi_bench_begin();
}

std::vector<std::pair<std::string, double>> chargedKernels() {
  std::vector<std::pair<std::string, double>> out(costs().begin(), costs().end());
  std::sort(out.begin(), out.end());
  return out;
}

// Makes every page of [p, p + bytes) present and writable in this mapping without a fault per page
// later: MADV_POPULATE_WRITE (Linux 5.14) where the kernel has it, else a write to each page.
void prefault(void* p, std::size_t bytes) {
#ifdef MADV_POPULATE_WRITE
  if (madvise(p, bytes, MADV_POPULATE_WRITE) == 0) return;
#endif
  auto* b = static_cast<volatile unsigned char*>(p);
  for (std::size_t i = 0; i < bytes; i += 4096) b[i] = 0;
}

// Mapping a shared buffer is the simulation's own work, not the rank's, and so is the first write
// to each page of its private prefix (a page fault for every 4 KiB, about 15 us each on the dev
// VM: more than compositing the page). Both are done here and not charged: a real rank's allocator
// hands out memory it touched before (core/host_memory.hpp). The shared part is left unfaulted:
// the compositing kernels do not run on it (they are charged), and page tables for every rank's
// mappings of the whole image would not fit (4096 ranks × 1 GB at 64 Mpx: 9 GB of them).
void* allocateBuffer(std::size_t bytes) {
  if (!approximatingNow || bytes < kSharedThreshold) return ::operator new(bytes);
  const std::size_t prefix = std::min(bytes, kPrivateBytes);
  const std::array<std::size_t, 2> shared{prefix, bytes};
  smpi_bench_end();
  void* p = SMPI_PARTIAL_SHARED_MALLOC(bytes, shared.data(), 1);
  prefault(p, prefix);
  smpi_bench_begin();
  return p;
}

void releaseBuffer(void* p, std::size_t) noexcept {
  std::vector<std::pair<std::size_t, std::size_t>> privateBlocks;
  std::size_t offset = 0;
  if (p == nullptr || smpi_is_shared(p, privateBlocks, &offset) == 0) {
    ::operator delete(p);
    return;
  }
  smpi_bench_end();
  SMPI_SHARED_FREE(p);
  smpi_bench_begin();
}

#else

bool simulated() {
  return false;
}

void setApproximation(bool on) {
  if (on) throw InternalError("mpi::setApproximation: only an SMPI build approximates");
}

bool approximating() {
  return false;
}

void chargeCompute(std::string_view, std::size_t,
                   const std::function<std::function<void()>(std::size_t)>&) {
  throw InternalError("mpi::chargeCompute: only an SMPI build approximates");
}

std::vector<std::pair<std::string, double>> chargedKernels() {
  return {};
}

void* allocateBuffer(std::size_t bytes) {
  return ::operator new(bytes);
}

void releaseBuffer(void* p, std::size_t) noexcept {
  ::operator delete(p);
}

#endif

}  // namespace cl::mpi
