/* The evaluator's MPI backend: rank 0 hands a job queue's designs out to the serving ranks one
 * at a time while its own threads simulate too; the other ranks serve. Without MPI, rank 0's
 * side is the threads backend and serving returns at once. Internal to libtentacle-host. */
#ifndef TENTACLE_CORE_BACKEND_MPI_H
#define TENTACLE_CORE_BACKEND_MPI_H

#include <tentacle/host/sim.h>

#include "jobqueue.h"

/* Rank 0: broadcasts q's n designs, then until the queue runs dry gives each serving rank that
 * asks the next job and puts the results it returns; meanwhile simulates on nthreads threads
 * with sims (as tn_backend_threads_run). Returns when every job is put. */
void tn_backend_mpi_run(tn_jobqueue *q, tn_sim *const *sims, int nthreads);

/* A rank other than 0: simulates with sim the jobs of each batch rank 0 announces, until rank
 * 0 finalises. Returns at once on rank 0 or without MPI. */
void tn_backend_mpi_serve(tn_sim *sim);

#endif
