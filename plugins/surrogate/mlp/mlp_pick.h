/* threads = 0: each epoch of a fit on two threads or on one, whichever has been faster. The
 * choice depends on time only, never on a result: both ways give the same bits. */
#ifndef TENTACLE_MLP_PICK_H
#define TENTACLE_MLP_PICK_H

#define MLP_PROBE 25      /* epochs before the slower way is tried again */
#define MLP_PROBE_MAX 200 /* ... at most, after tries that found it slower still */

typedef struct mlp_pick {
    double sec[2]; /* the last seconds an epoch took on one thread, on two */
    int warm;      /* the first epochs, which try both ways in turn */
    int gap;       /* epochs between tries of the slower way */
    int probe_at;  /* the next try */
} mlp_pick;

/* Starts a fit of ntrain rows from what an earlier fit learnt (row_sec: an epoch's seconds
 * per row on one thread and on two; gap), or, with gap 0, with four epochs trying both ways. */
void mlp_pick_start(mlp_pick *p, const double row_sec[2], int gap, int ntrain);

/* Whether epoch e runs on two threads: the way whose last epoch was faster, but for the first
 * epochs and the tries of the other way. */
int mlp_pick_two(const mlp_pick *p, int e);

/* Records that epoch e took sec seconds on two threads (two) or one. A try of the slower way
 * that finds it slower still doubles the gap to the next try, up to MLP_PROBE_MAX; one that
 * finds it faster starts the gaps again at MLP_PROBE. */
void mlp_pick_timed(mlp_pick *p, int e, int two, double sec);

/* What this fit learnt, for the next fit (mlp_pick_start): 0, and nothing written, unless
 * both ways were timed. */
int mlp_pick_keep(const mlp_pick *p, int ntrain, double row_sec[2], int *gap);

#endif
