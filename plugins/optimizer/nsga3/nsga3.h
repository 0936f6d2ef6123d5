/* NSGA-III's parts, private to the plugin (tests/nsga3 compiles refdirs.c and niching.c to
 * test them directly). The ranking under constrained domination is the runtime's
 * (tn_pareto_rank_constrained, pareto.h), as are SBX and polynomial mutation (variation.h).
 *
 * Deb and Jain (2014), "An evolutionary many-objective optimization algorithm using
 * reference-point-based nondominated sorting approach, Part I: solving problems with box
 * constraints", and Jain and Deb (2014), Part II, for the constrained tournament and
 * constrained domination. Points are n rows of m objectives, row-major, minimised. */
#ifndef TN_NSGA3_H
#define TN_NSGA3_H

#include <tentacle/optimizer.h>

typedef struct nsga3_opts {
    int population, generations, divisions;
    double crossover, eta_c, mutation, eta_m;
    int archive;
} nsga3_opts;

/* ---- refdirs.c: Das and Dennis's structured reference directions ---- */

/** The number of Das-Dennis directions for m objectives and h divisions, C(h + m - 1, m - 1)
 * (1 for m = 1), or -1 when it exceeds limit (or m < 1, or h < 1 with m > 1). */
long nsga3_das_dennis_count(int m, int h, long limit);

/** Writes the Das-Dennis directions (every w with w_j = k_j / h, k_j >= 0 integers summing to
 * h) into w (count x m, row-major), in lexicographic order of (k_1, ..., k_m) descending, and
 * returns their number. The last coordinate is h minus the others' k, divided by h, so each
 * row's numerators sum to h exactly. m = 1 gives the single direction 1; h < 1 none. Returns
 * TN_ERR_NOMEM on no memory. */
int nsga3_das_dennis(int m, int h, double *w);

/** The largest h >= 1 whose direction count does not exceed n (1 if even h = 1 exceeds it). */
int nsga3_divisions_for(int m, int n);

/* ---- niching.c: normalisation, association and niche-preserving selection ---- */

/** The normalisation of the members idx[0..k) of f (Deb and Jain, section IV-C): the ideal
 * point z (the least of each objective), the extreme point of each axis j (the member that
 * minimises the achievement scalarising function max_i (f_i - z_i) / w_i with w = e_j, the
 * other weights 1e-6), and the intercepts a (m) of the hyperplane through the m extreme
 * points on the axes of f - z. When the extreme points are degenerate (the linear system is
 * singular, or an intercept is not positive and finite), each intercept falls back to the
 * largest f_j - z_j among the members (and to 1 where that is 0 too). Non-finite objectives
 * (failed points) are left out of all three. Returns 1 if the
 * hyperplane was used, 0 if the fallback was, or TN_ERR_NOMEM. */
int nsga3_normalize(int k, int m, const double *f, const int *idx, double *z, double *a);

/** Associates each of the n normalised points fn (n x m) with the reference direction (nr x
 * m, not necessarily unit) whose line through the origin is nearest in perpendicular
 * distance: niche[i] is its index (the first of equal distances) and dist[i] the distance.
 * A point with a non-finite coordinate gets niche 0 and distance INFINITY. */
void nsga3_associate(int n, int m, const double *fn, int nr, const double *w, int *niche,
                     double *dist);

/** The niche-preserving operation: picks need of the nl candidates (their niche and dist)
 * given count[] (nr entries, the niche counts of the members already kept; updated). While
 * picks remain, a direction of least count among those still holding unpicked candidates is
 * chosen (at random among ties, by rng), and its candidate of least distance is picked when
 * its count is 0, a random one of its candidates otherwise. Writes the picked candidates'
 * positions (0..nl) into pick and returns need, or TN_ERR_NOMEM. With rng NULL the ties go to
 * the lowest index (the direction, then the candidate). */
int nsga3_niche_select(int nl, const int *niche, const double *dist, int nr, int *count,
                       int need, tn_rng *rng, int *pick);

/** The whole environmental selection of NSGA-III on n points (f, their rank from
 * tn_pareto_rank_constrained):
 * whole fronts while they fit in keep, then the niche-preserving operation on the front that
 * overflows, after normalising the selected fronts with nsga3_normalize. Writes the kept
 * indices into sel (keep entries; the whole fronts in index order, then the picks). w holds
 * the nr reference directions. Returns 0 or TN_ERR_NOMEM. */
int nsga3_select(int n, int m, const double *f, const int *rank, int keep, int nr,
                 const double *w, tn_rng *rng, int *sel);

/* ---- variation.c ---- */

/** Fills n children (n even; cx, n x dim) from the n parents px: binary tournaments on violation
 * (cv NULL or n entries: the smaller wins, equal ones by a coin, so unconstrained parents are
 * picked at random as in Deb and Jain), SBX with probability o->crossover and polynomial
 * mutation with per-variable probability pmut. */
void nsga3_offspring(const nsga3_opts *o, double pmut, const tn_problem *p, tn_rng *rng, int n,
                     const double *px, const double *cv, double *cx);

/* ---- archive.c: the external archive of non-dominated points ---- */

typedef struct nsga3_archive {
    int n, cap, room;   /* points held, the most kept, allocated rows */
    int dim, m;
    double *x, *f;      /* room x dim, room x m */
    int nr;             /* the thinning's reference directions */
    double *w;          /* nr x m */
} nsga3_archive;

/** An empty archive keeping at most cap points of dim variables and m objectives, with the
 * thinning directions for cap (nsga3_divisions_for). 0 or TN_ERR_NOMEM. */
int nsga3_archive_init(nsga3_archive *a, int cap, int dim, int m);
void nsga3_archive_free(nsga3_archive *a);

/** Adds the n evaluated points with finite objectives and zero violation (cv NULL: all),
 * keeps the distinct non-dominated points of the union, and when they are more than twice
 * cap thins them (nsga3_archive_thin; the slack spares a thinning every generation). 0 or
 * TN_ERR_NOMEM. */
int nsga3_archive_add(nsga3_archive *a, int n, const double *x, const double *f,
                      const double *cv, tn_rng *rng);

/** Thins the archive to cap points when it holds more: nsga3_select on its single front (the
 * normalisation of its members, association with the archive's directions, niching). 0 or
 * TN_ERR_NOMEM. */
int nsga3_archive_thin(nsga3_archive *a, tn_rng *rng);

#endif
