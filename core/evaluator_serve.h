/* The evaluator on an MPI rank other than 0. Internal to tentacle (the command), not an
 * installed header. */
#ifndef TENTACLE_CORE_EVALUATOR_SERVE_H
#define TENTACLE_CORE_EVALUATOR_SERVE_H

#include <tentacle/host/evaluator.h>

/* On a rank other than 0: simulates the batches that rank 0's tn_evaluate hands out, until
 * rank 0 finalises (tn_mpi_finalize); then returns 0. Returns 0 at once on rank 0 or without
 * MPI. */
TN_API int tn_evaluator_serve(tn_evaluator *ev);

#endif
