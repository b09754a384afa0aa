#pragma once
// RAII for MPI_Init/MPI_Finalize. The same binary runs under mpirun and alone: started without a
// launcher, Open MPI initialises as a singleton and the job has one rank.
namespace cl::mpi {

class Environment {
 public:
  Environment(int& argc, char**& argv);
  ~Environment();
  Environment(const Environment&) = delete;
  Environment& operator=(const Environment&) = delete;
};

}  // namespace cl::mpi
