// Runs a Work_job (study/work_job.h) over the processes an MPI launcher
// (mpirun, srun) started: rank 0 coordinates (prepare, dynamic scheduling of the
// units, finish) and works on units too; every rank runs one unit at a time
// with its own threads. Layout, failure and resume behaviour: docs/cluster.md.
//
// Guarantees:
//  - MPI is initialised only inside run_job_under_mpi(), and only when
//    launched_by_mpi(): a process started without a launcher never touches
//    MPI (and a build without MPI never links it).
//  - A unit that fails on any rank stops the others at their next safe point;
//    every rank returns or throws, none waits forever: rank 0 throws
//    silo::Error "rank R, UNIT: MESSAGE" (or Stopped after a stop request)
//    after MPI_Finalize, the other ranks return (the job's exit status is rank
//    0's). A rank that dies (SIGKILL) makes the launcher end the job with a
//    non-zero status.
//  - Nothing goes over MPI but unit numbers and messages: ranks write their
//    units' files into the job's folder themselves (a shared file system).
#pragma once
#include <functional>

#include "study/run_control.h"
#include "study/work_job.h"

namespace silo::study::mpi {

// True if this build can run under MPI (cmake found MPI).
bool available();

// Processes the launcher started, read from its environment (OpenMPI's
// OMPI_COMM_WORLD_SIZE, PMIx, PMI, Slurm's srun); 0 when not launched by one.
int launched_processes();

// Throws silo::Error if the process was launched as one of several (K > 1)
// by an MPI launcher but this build has no MPI (each copy would otherwise run
// the whole job on the same folder); `what` names the command.
void require_mpi_if_launched(const std::string& what);

// True if an MPI launcher started this process (and the build has MPI).
bool launched_by_mpi();

// Initialises MPI, builds the job on every rank with `make_job` (its errors on
// a rank other than 0 are reported by rank 0), runs it, finalises MPI.
// `control.progress` receives, on rank 0 only, one task "units" counting the
// finished units, and the progress of `finish`; control.threads is each rank's
// thread count. Returns true on rank 0 (which ran `finish`; a front end prints
// results there only), false on the others.
bool run_job_under_mpi(const std::function<Work_job()>& make_job, const Run_control& control);

}  // namespace silo::study::mpi
