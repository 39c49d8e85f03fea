# silo::study_mpi: the MPI transport of the study's work jobs (mpi_runner.h).
# Built with MPI when cmake finds it (Debian: libopenmpi-dev, openmpi-bin) and
# SILO_MPI is not OFF; without MPI the same functions say so at run time.
add_library(silo_study_mpi STATIC mpi_runner.cpp)
target_include_directories(silo_study_mpi PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
add_library(silo::study_mpi ALIAS silo_study_mpi)
silo_configure_target(silo_study_mpi)
target_link_libraries(silo_study_mpi PUBLIC silo_study PRIVATE OpenMP::OpenMP_CXX)
if(SILO_HAVE_MPI)
  target_link_libraries(silo_study_mpi PRIVATE MPI::MPI_CXX)
  target_compile_definitions(silo_study_mpi PRIVATE SILO_HAVE_MPI=1)
endif()
