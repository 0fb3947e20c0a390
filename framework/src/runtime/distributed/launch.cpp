#include <cstdlib>
#include <string>

#include "ho2/runtime/distributed.hpp"

namespace ho2 {

// Open MPI's mpirun and MPICH's Hydra (and Intel MPI's, and srun --mpi=pmi2) tell
// their processes the job's size before MPI starts.
int launched_ranks() {
  for (const char* variable : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    const char* value = std::getenv(variable);
    if (value == nullptr || *value == '\0') continue;
    char* end = nullptr;
    const long n = std::strtol(value, &end, 10);
    if (end != value && *end == '\0' && n > 0) return static_cast<int>(n);
  }
  return 1;
}

}  // namespace ho2
