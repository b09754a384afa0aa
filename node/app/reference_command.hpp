#pragma once
// `clusterlight reference ao [CONFIG] -o REF.exr`: the Embree ground truth of the ambient pass
// (node/reference/ao_reference.hpp) for the config's camera, R and μ. Under mpirun the rows are
// split among the ranks (tile grid) and gathered; each rank traces with its share of the cores.
#include <string>
#include <vector>

#include "mpi/communicator.hpp"

namespace cl {

struct ReferenceOptions {
  std::string config;  // empty: the embedded default scene
  std::string output;  // empty: out/<config name>.ao-reference.exr
  std::vector<std::string> sets;
  double error = 0.01;  // 95 % half-width per pixel
  int maxRays = 16384;
  bool quiet = false;
};

[[nodiscard]] int runReferenceAo(const mpi::Communicator& world, ReferenceOptions options);

}  // namespace cl
