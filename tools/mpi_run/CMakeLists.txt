# The MPI driver of a validation run (mpirun -n N asmv validate). Built only with
# ASMV_WITH_MPI; the only target that links MPI. See tools/mpi_run/README.md.
asmv_add_library(mpi_run
  SOURCES mpi_run.cc
  PUBLIC_LIBS asmv::validation_run
  PRIVATE_LIBS MPI::MPI_CXX
)
