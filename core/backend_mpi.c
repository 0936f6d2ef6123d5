/* The evaluator's MPI backend. For each batch, rank 0 broadcasts the designs, hands them out
 * one at a time (its own threads simulate too) and puts each result into the job queue, which
 * alone writes the store, in the queue's order. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "backend_mpi.h"
#include "backend_threads.h"
#include "mpi_world.h"

#ifdef TN_HAVE_MPI

typedef struct msg {
    int idx; /* -1: the first request */
    int pad;
    tn_sim_result r;
} msg;

typedef struct pool_arg {
    tn_jobqueue *q;
    tn_sim *const *sims;
    int nthreads;
} pool_arg;

static void *pool(void *p) {
    pool_arg *a = p;
    tn_backend_threads_run(a->q, a->sims, a->nthreads);
    return NULL;
}

void tn_backend_mpi_run(tn_jobqueue *q, tn_sim *const *sims, int nthreads) {
    int size = tn_mpi_size();
    if (size < 2) {
        tn_backend_threads_run(q, sims, nthreads);
        return;
    }
    tn_mpi_command_batch(q->n, q->dim);
    MPI_Request rq;
    MPI_Ibcast((void *)q->x, q->n * q->dim, MPI_DOUBLE, 0, MPI_COMM_WORLD, &rq);
    tn_mpi_wait_gently(&rq, NULL);
    pool_arg a = { q, sims, nthreads };
    pthread_t th;
    int local = pthread_create(&th, NULL, pool, &a) == 0;
    int active = size - 1;
    msg m;
    while (active > 0) {
        MPI_Status s;
        MPI_Irecv(&m, (int)sizeof m, MPI_BYTE, MPI_ANY_SOURCE, 1, MPI_COMM_WORLD, &rq);
        tn_mpi_wait_gently(&rq, &s);
        if (m.idx >= 0) tn_jobqueue_put(q, m.idx, &m.r);
        int next = tn_jobqueue_next(q);
        MPI_Send(&next, 1, MPI_INT, s.MPI_SOURCE, 2, MPI_COMM_WORLD);
        if (next < 0) active--;
    }
    if (local) pthread_join(th, NULL);
    else tn_backend_threads_run(q, sims, 1);
}

void tn_backend_mpi_serve(tn_sim *sim) {
    if (tn_mpi_size() < 2 || tn_mpi_rank() == 0) return;
    double *x = NULL;
    size_t cap = 0;
    int n, dim;
    while (tn_mpi_command_wait(&n, &dim)) {
        size_t need = (size_t)n * (size_t)dim;
        if (need > cap) {
            double *nx = realloc(x, need * sizeof *x);
            if (!nx) {
                fprintf(stderr, "tentacle: rank %d: out of memory for %d designs\n", tn_mpi_rank(), n);
                tn_mpi_abort(1);
            }
            x = nx;
            cap = need;
        }
        MPI_Request rq;
        MPI_Ibcast(x, n * dim, MPI_DOUBLE, 0, MPI_COMM_WORLD, &rq);
        tn_mpi_wait_gently(&rq, NULL);
        msg m;
        memset(&m, 0, sizeof m);
        m.idx = -1;
        for (;;) {
            int next;
            MPI_Send(&m, (int)sizeof m, MPI_BYTE, 0, 1, MPI_COMM_WORLD);
            MPI_Irecv(&next, 1, MPI_INT, 0, 2, MPI_COMM_WORLD, &rq);
            tn_mpi_wait_gently(&rq, NULL);
            if (next < 0) break;
            tn_sim_run(sim, x + (size_t)next * (size_t)dim, &m.r);
            m.idx = next;
        }
    }
    free(x);
}

#else

void tn_backend_mpi_run(tn_jobqueue *q, tn_sim *const *sims, int nthreads) {
    tn_backend_threads_run(q, sims, nthreads);
}

void tn_backend_mpi_serve(tn_sim *sim) { (void)sim; }

#endif
