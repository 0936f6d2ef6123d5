/* The evaluator's threads backend: simulates a job queue's designs on a pool of threads, one
 * simulator each. Internal to libtentacle-host. */
#ifndef TENTACLE_CORE_BACKEND_THREADS_H
#define TENTACLE_CORE_BACKEND_THREADS_H

#include <tentacle/host/sim.h>

#include "jobqueue.h"

/* The most threads a pool runs (more are run as this many). */
#define TN_BACKEND_MAX_THREADS 256

/* Simulates q's jobs until it runs dry, on nthreads threads (1: the caller's thread alone; at
 * most TN_BACKEND_MAX_THREADS); thread t uses sims[t], which no one else may use meanwhile. If
 * no thread can be started, the caller's thread does all the work with sims[0]. Returns when
 * every job is put. */
void tn_backend_threads_run(tn_jobqueue *q, tn_sim *const *sims, int nthreads);

#endif
