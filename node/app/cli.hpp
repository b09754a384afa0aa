#pragma once
// The command line: `clusterlight render [CONFIG] -o OUT.exr [--set key=value]... [--mode tiles]
// [--stats FILE.json]`, `clusterlight reference ao [CONFIG] -o REF.exr` and `clusterlight info`.
// Every rank runs it with the same arguments.
#include "mpi/communicator.hpp"

namespace cl {

// Returns the exit status; throws mpi::JobFailure when the job fails as a whole.
int runCli(const mpi::Communicator& world, int argc, char** argv);

}  // namespace cl
