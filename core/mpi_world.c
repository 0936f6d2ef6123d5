/* The MPI world: when tentacle is built with OpenMPI and started by mpirun, rank 0 runs the
 * command and the other ranks serve it (backend_mpi.c). This file holds the lifecycle, the
 * ranks' agreement and rank 0's commands (a batch follows, or stop). When rank 0 finalises, it
 * tells the other ranks to stop. */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <time.h>

#include "mpi_world.h"

#ifdef TN_HAVE_MPI

static int mpi_on = 0;
static int serving = 0; /* rank 0: the other ranks wait for commands and must be stopped */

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

void tn_mpi_wait_gently(MPI_Request *rq, MPI_Status *st) {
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
    tn_mpi_wait_gently(&rq, NULL);
}

void tn_mpi_command_batch(int n, int dim) {
    head h = { 1, n, dim };
    bcast_head(&h);
}

int tn_mpi_command_wait(int *n, int *dim) {
    head h;
    bcast_head(&h);
    *n = h.n;
    *dim = h.dim;
    return h.cmd == 1;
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

#else

void tn_mpi_init(int *argc, char ***argv) { (void)argc; (void)argv; }
void tn_mpi_finalize(void) {}
int tn_mpi_rank(void) { return 0; }
int tn_mpi_size(void) { return 1; }
int tn_mpi_agree(int ok) { return ok; }
void tn_mpi_abort(int status) { exit(status); }
void tn_mpi_command_batch(int n, int dim) { (void)n; (void)dim; }
int tn_mpi_command_wait(int *n, int *dim) {
    *n = *dim = 0;
    return 0;
}

#endif
