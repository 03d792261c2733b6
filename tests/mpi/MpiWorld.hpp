#pragma once
// The MPI tests' rank and size in MPI_COMM_WORLD.
#include <mpi.h>

namespace tlsph::test
{
inline int worldRank()
{
    int r = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
}
inline int worldSize()
{
    int s = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &s);
    return s;
}
} // namespace tlsph::test
