/* NSGA-II's parts, private to the plugin. */
#ifndef TN_NSGA2_H
#define TN_NSGA2_H

#include <tentacle/optimizer.h>

typedef struct nsga2_opts {
    int population, generations;
    double crossover, eta_c, mutation, eta_m;
} nsga2_opts;

/* variation.c: fills the n children (n x dim in cx) from the n parents px (with their rank and
 * crowding) by two rounds of shuffled binary tournaments, SBX and polynomial mutation. perm
 * has room for n ints. pmut is the per-variable mutation probability. */
void nsga2_offspring(const nsga2_opts *o, double pmut, const tn_problem *p, tn_rng *rng, int n,
                     const double *px, const int *rank, const double *crowd, double *cx,
                     int *perm);

/* survival.c: the work arrays of the (mu + lambda) survival of 2n individuals. */
typedef struct nsga2_work {
    int *rank2, *order, *sel;   /* 2n each */
    int *fstart;                /* 2n + 1 */
    double *crowd2, *dtmp;      /* 2n each */
    double *xtmp, *ftmp;        /* n x dim, n x nobj */
    double *vtmp;               /* n */
} nsga2_work;

int nsga2_work_alloc(nsga2_work *w, int n, int dim, int nobj);
void nsga2_work_free(nsga2_work *w);

/* Ranks the n individuals of f (tn_pareto_rank_constrained: viol, n total violations, or NULL
 * for Pareto alone) and crowds them within their fronts (rank and crowd get n entries). Returns
 * 0 or TN_ERR_NOMEM. */
int nsga2_assess(int n, int m, const double *f, const double *viol, int *rank, double *crowd);

/* Keeps the best n of the 2n individuals in x, f and viol (parents then children; viol NULL
 * without constraints) by rank then crowding, moved into the first n rows, with their rank and
 * crowding (within their front of the 2n). Returns 0 or TN_ERR_NOMEM. */
int nsga2_survive(int n, int dim, int m, double *x, double *f, double *viol, int *rank,
                  double *crowd, nsga2_work *w);

#endif
