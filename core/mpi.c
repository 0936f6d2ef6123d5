/* MPI: when tentacle is built with OpenMPI and started by mpirun, a batch is shared among the
 * ranks. Rank 0 hands out designs one at a time (its own threads simulate too), receives each
 * result and alone writes the store; at the end every rank receives every result. */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>

#include "evaluator_impl.h"

#ifdef TN_HAVE_MPI
#include <mpi.h>

static int mpi_on = 0;

void tn_mpi_init(int *argc, char ***argv) {
    if (!getenv("OMPI_COMM_WORLD_SIZE") && !getenv("PMI_SIZE") && !getenv("PMIX_RANK")) return;
    int provided;
    MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
    mpi_on = 1;
}

void tn_mpi_finalize(void) {
    if (mpi_on) MPI_Finalize();
    mpi_on = 0;
}

int tn_mpi_rank(void) {
    int r = 0;
    if (mpi_on) MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
}

int tn_mpi_size(void) {
    int s = 1;
    if (mpi_on) MPI_Comm_size(MPI_COMM_WORLD, &s);
    return s;
}

typedef struct msg {
    int idx;  /* -1: the first request */
    int pad;
    tn_sim_result r;
} msg;

typedef struct pool_arg {
    tn_evaluator *ev;
    tn_eval_job *job;
} pool_arg;

static void *pool(void *p) {
    pool_arg *a = p;
    tn_eval_run_threads(a->ev, a->job, a->ev->nthreads);
    return NULL;
}

int tn_eval_run_mpi(tn_evaluator *ev, tn_eval_job *job, int n, int *dup_of) {
    int rank = tn_mpi_rank(), size = tn_mpi_size();
    MPI_Bcast(&job->ntodo, 1, MPI_INT, 0, MPI_COMM_WORLD);
    MPI_Bcast(job->todo, job->ntodo, MPI_INT, 0, MPI_COMM_WORLD);
    msg m;
    if (rank == 0) {
        pool_arg a = { ev, job };
        pthread_t th;
        int local = pthread_create(&th, NULL, pool, &a) == 0;
        int active = size - 1;
        while (active > 0) {
            MPI_Status s;
            MPI_Recv(&m, (int)sizeof m, MPI_BYTE, MPI_ANY_SOURCE, 1, MPI_COMM_WORLD, &s);
            if (m.idx >= 0) tn_eval_finish(job, m.idx, &m.r);
            int next = tn_eval_next(job);
            MPI_Send(&next, 1, MPI_INT, s.MPI_SOURCE, 2, MPI_COMM_WORLD);
            if (next < 0) active--;
        }
        if (local) pthread_join(th, NULL);
        else tn_eval_run_threads(ev, job, 1);
    } else {
        memset(&m, 0, sizeof m);
        m.idx = -1;
        for (;;) {
            int next;
            MPI_Send(&m, (int)sizeof m, MPI_BYTE, 0, 1, MPI_COMM_WORLD);
            MPI_Recv(&next, 1, MPI_INT, 0, 2, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            if (next < 0) break;
            tn_sim_run(ev->sim[0], job->x + (size_t)next * job->dim, &m.r);
            m.idx = next;
        }
    }
    /* Every rank ends with every result. */
    MPI_Bcast(job->res, (int)((size_t)n * sizeof(tn_sim_result)), MPI_BYTE, 0, MPI_COMM_WORLD);
    MPI_Bcast(dup_of, n, MPI_INT, 0, MPI_COMM_WORLD);
    long counts[3] = { job->done, job->failed, job->cached };
    MPI_Bcast(counts, 3, MPI_LONG, 0, MPI_COMM_WORLD);
    job->done = counts[0];
    job->failed = counts[1];
    job->cached = counts[2];
    int src = job->store_rc;
    MPI_Bcast(&src, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (rank != 0 && src) job->store_rc = src;
    return 0;
}

#else

void tn_mpi_init(int *argc, char ***argv) { (void)argc; (void)argv; }
void tn_mpi_finalize(void) {}
int tn_mpi_rank(void) { return 0; }
int tn_mpi_size(void) { return 1; }

int tn_eval_run_mpi(tn_evaluator *ev, tn_eval_job *job, int n, int *dup_of) {
    (void)n;
    (void)dup_of;
    return tn_eval_run_threads(ev, job, ev->nthreads);
}

#endif
