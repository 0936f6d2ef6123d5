/* MPI: when tentacle is built with OpenMPI and started by mpirun, rank 0 runs the command
 * (a design of experiments or a whole study) and the other ranks serve it: for each batch,
 * rank 0 broadcasts the designs, hands them out one at a time (its own threads simulate too),
 * receives each result and alone writes the store. When rank 0 finalises, it tells the other
 * ranks to stop. Waits poll with short sleeps, so that a rank waiting for work (while rank 0
 * fits a surrogate, say) leaves its core to the others. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "evaluator_impl.h"

#ifdef TN_HAVE_MPI
#include <mpi.h>

static int mpi_on = 0;
static int serving = 0; /* rank 0: the other ranks wait for batches and must be stopped */

void tn_mpi_init(int *argc, char ***argv) {
    if (!getenv("OMPI_COMM_WORLD_SIZE") && !getenv("PMI_SIZE") && !getenv("PMIX_RANK")) return;
    int provided;
    MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
    mpi_on = 1;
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

/* Completes a request, sleeping 0.2 ms between tests instead of spinning. */
static void wait_gently(MPI_Request *rq, MPI_Status *st) {
    const struct timespec nap = { 0, 200000 };
    int done = 0;
    for (;;) {
        MPI_Test(rq, &done, st ? st : MPI_STATUS_IGNORE);
        if (done) return;
        nanosleep(&nap, NULL);
    }
}

/* The head of each broadcast from rank 0: a batch of n designs of dim values, or the end. */
typedef struct head {
    int cmd; /* 1: a batch follows; 0: stop */
    int n, dim;
} head;

static void bcast_head(head *h) {
    MPI_Request rq;
    MPI_Ibcast(h, 3, MPI_INT, 0, MPI_COMM_WORLD, &rq);
    wait_gently(&rq, NULL);
}

int tn_mpi_agree(int ok) {
    if (!mpi_on) return ok;
    int all = 0;
    MPI_Allreduce(&ok, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    if (all && tn_mpi_rank() == 0 && tn_mpi_size() > 1) serving = 1;
    return all;
}

void tn_mpi_abort(int status) {
    if (mpi_on) MPI_Abort(MPI_COMM_WORLD, status);
    exit(status);
}

void tn_mpi_finalize(void) {
    if (serving) {
        head h = { 0, 0, 0 };
        bcast_head(&h);
        serving = 0;
    }
    if (mpi_on) MPI_Finalize();
    mpi_on = 0;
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

/* Rank 0's side of a batch. */
int tn_eval_run_mpi(tn_evaluator *ev, tn_eval_job *job, int n) {
    int size = tn_mpi_size();
    head h = { 1, n, job->dim };
    bcast_head(&h);
    MPI_Request rq;
    MPI_Ibcast((void *)job->x, n * job->dim, MPI_DOUBLE, 0, MPI_COMM_WORLD, &rq);
    wait_gently(&rq, NULL);
    pool_arg a = { ev, job };
    pthread_t th;
    int local = pthread_create(&th, NULL, pool, &a) == 0;
    int active = size - 1;
    msg m;
    while (active > 0) {
        MPI_Status s;
        MPI_Irecv(&m, (int)sizeof m, MPI_BYTE, MPI_ANY_SOURCE, 1, MPI_COMM_WORLD, &rq);
        wait_gently(&rq, &s);
        if (m.idx >= 0) tn_eval_finish(job, m.idx, &m.r);
        int next = tn_eval_next(job);
        MPI_Send(&next, 1, MPI_INT, s.MPI_SOURCE, 2, MPI_COMM_WORLD);
        if (next < 0) active--;
    }
    if (local) pthread_join(th, NULL);
    else tn_eval_run_threads(ev, job, 1);
    return 0;
}

int tn_mpi_serve(tn_evaluator *ev) {
    if (!mpi_on || tn_mpi_rank() == 0) return 0;
    double *x = NULL;
    size_t cap = 0;
    for (;;) {
        head h;
        bcast_head(&h);
        if (h.cmd != 1) break;
        size_t need = (size_t)h.n * (size_t)h.dim;
        if (need > cap) {
            double *nx = realloc(x, need * sizeof *x);
            if (!nx) {
                fprintf(stderr, "tentacle: rank %d: out of memory for %d designs\n", tn_mpi_rank(), h.n);
                tn_mpi_abort(1);
            }
            x = nx;
            cap = need;
        }
        MPI_Request rq;
        MPI_Ibcast(x, h.n * h.dim, MPI_DOUBLE, 0, MPI_COMM_WORLD, &rq);
        wait_gently(&rq, NULL);
        msg m;
        memset(&m, 0, sizeof m);
        m.idx = -1;
        for (;;) {
            int next;
            MPI_Send(&m, (int)sizeof m, MPI_BYTE, 0, 1, MPI_COMM_WORLD);
            MPI_Irecv(&next, 1, MPI_INT, 0, 2, MPI_COMM_WORLD, &rq);
            wait_gently(&rq, NULL);
            if (next < 0) break;
            tn_sim_run(ev->sim[0], x + (size_t)next * (size_t)h.dim, &m.r);
            m.idx = next;
        }
    }
    free(x);
    return 0;
}

#else

void tn_mpi_init(int *argc, char ***argv) { (void)argc; (void)argv; }
void tn_mpi_finalize(void) {}
int tn_mpi_rank(void) { return 0; }
int tn_mpi_size(void) { return 1; }
int tn_mpi_agree(int ok) { return ok; }
void tn_mpi_abort(int status) { exit(status); }
int tn_mpi_serve(tn_evaluator *ev) { (void)ev; return 0; }

int tn_eval_run_mpi(tn_evaluator *ev, tn_eval_job *job, int n) {
    (void)n;
    return tn_eval_run_threads(ev, job, ev->nthreads);
}

#endif
