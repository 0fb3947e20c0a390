// A build without the MPI transport (CMake option HO2_MPI=OFF): a distributed run is
// a clear error that names the fix.
#include "ho2/runtime/distributed.hpp"

namespace ho2 {

bool built_with_mpi() { return false; }

RankOutcome train_distributed(const ExperimentConfig& deciding, const std::function<DistributedRun()>&) {
  throw ConfigError({deciding.diagnostic(
      "runner.distributed", "\"mpi\" needs an ho2 built with MPI: install libopenmpi-dev and openmpi-bin "
                            "(./ho2.sh does) and configure with -DHO2_MPI=ON")});
}

}  // namespace ho2
