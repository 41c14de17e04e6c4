// SPDX-License-Identifier: MIT
// The `mpi` component from a downstream project: <slosh/campaign/mpi.hpp> compiles and links
// against slosh::mpi (MPI::MPI_CXX). Not started by an MPI launcher, it must say so and never
// initialize MPI.
#include <slosh/campaign/mpi.hpp>

#include <cstdio>

int main() {
  if (slosh::campaign::mpi::launched_by_mpi()) {
    std::puts("unexpected: launched_by_mpi() outside an MPI launcher");
    return 1;
  }
  int initialized = 1;
  MPI_Initialized(&initialized);
  std::printf("slosh::mpi consumer: not under an MPI launcher, MPI initialized = %d\n",
              initialized);
  return initialized == 0 ? 0 : 1;
}
