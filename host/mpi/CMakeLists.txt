# np_host_mpi: training episodes spread over MPI processes (Open MPI from Debian). Built where
# MPI is found; `neatpilot train --mpi` says so where it is not.
add_library(np_host_mpi src/mpi_farm.cpp)
target_include_directories(np_host_mpi PUBLIC include)
target_link_libraries(np_host_mpi PUBLIC np_host_lib MPI::MPI_CXX PRIVATE np_warnings)
