/* tentacle: the evaluator. It simulates batches of designs in parallel, on threads (one per
 * core by default) or across MPI ranks, looking each design up in the store first and storing
 * each new result as it arrives. The results do not depend on the number of threads or ranks. */
#ifndef TENTACLE_EVALUATOR_H
#define TENTACLE_EVALUATOR_H

#include "tentacle/host/sim.h"
#include "tentacle/host/store.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct tn_evaluator tn_evaluator;

typedef struct tn_eval_stats {
    long total;      /* designs asked for */
    long cached;     /* found in the store */
    long simulated;  /* simulated now */
    long failed;     /* among all, failed (stored with their reason) */
    double wall_s;
} tn_eval_stats;

/** The threads a command runs its simulations (and grants its fits) on: [study] threads, or
 * one per core if 0; one under an MPI launcher of several ranks (each rank a process). */
TN_API int tn_evaluator_threads_of(const tn_runtime *rt);

/** An evaluator with tn_evaluator_threads_of simulators. */
TN_API int tn_evaluator_new(const tn_runtime *rt, tn_context *ctx, tn_evaluator **out);

/** Frees an evaluator. NULL is allowed. */
TN_API void tn_evaluator_free(tn_evaluator *ev);

/** The number of simulation threads. */
TN_API int tn_evaluator_threads(const tn_evaluator *ev);

/** The model's outputs (as tn_sim_outputs). */
TN_API const tn_output_desc *tn_evaluator_outputs(const tn_evaluator *ev, int *n);

/** The bytes tn_evaluate needs for a batch of n designs besides the designs themselves. */
TN_API size_t tn_evaluate_bytes(long n);

/** Allocates now the work of tn_evaluate for batches of up to n designs (kept until the
 * evaluator is freed), so that a caller can fail before it writes anything. Returns 0 or
 * TN_ERR_NOMEM. */
TN_API int tn_evaluator_reserve(tn_evaluator *ev, tn_context *ctx, long n);

/** Simulates n designs (n x dim) tagged with an iteration; res (n entries) may be NULL. A
 * design already in the store (or twice in the batch) is simulated once. Shows progress under
 * label when [study] progress is on. Returns 0, TN_ERR_INTERRUPTED after Ctrl-C (what finished
 * is stored), or the store's error. New results are stored in the batch's order, whatever
 * order they finish in. Under mpirun, rank 0 calls it and shares the batch with the ranks
 * that serve. */
TN_API int tn_evaluate(tn_evaluator *ev, tn_context *ctx, tn_store *st, int n, const double *x,
                       int iteration, tn_sim_result *res, const char *label, tn_eval_stats *stats);

#ifdef __cplusplus
}
#endif
#endif
