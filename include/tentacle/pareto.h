/* tentacle: Pareto tools. Every function minimises: a point a dominates b when a is no worse
 * in every objective and strictly better in at least one. Points are n rows of m objectives,
 * row-major (f[i * m + j] is objective j of point i).
 *
 * Hypervolume (exact):
 *   m = 1  the length ref - min f;
 *   m = 2  sort on the first objective and sweep, O(n log n);
 *   m = 3  the dimension sweep of Fonseca, Paquete and Lopez-Ibanez (2006, "An improved
 *          dimension-sweep algorithm for the hypervolume indicator"): sort on the third
 *          objective and keep the 2-D front of the points seen so far, updating its area as
 *          each point is inserted (a sorted array stands in for their balanced tree, so the
 *          worst case is O(n^2) moves of memory, O(n log n) searches);
 *   m >= 4 slicing on the last objective down to the 3-D case (the HSO scheme of Zitzler and
 *          of While, Hingston, Barone and Huband, 2006).
 * Points that do not strictly dominate the reference point (f_j < ref_j for every j) count
 * zero; duplicates count once; dominated points are allowed and add nothing. */
#ifndef TENTACLE_PARETO_H
#define TENTACLE_PARETO_H

#include "tentacle/export.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Nonzero if a dominates b (m objectives, minimisation). */
TN_API int tn_pareto_dominates(int m, const double *a, const double *b);

/** Non-dominated sorting: rank[i] = 0 for the non-dominated points, 1 for those dominated only
 * by rank-0 points, and so on (Deb's fronts; identical points share a rank). Uses the
 * efficient non-dominated sort of Zhang et al. (2015): O(n log n) for m = 2 and at most
 * O(m n^2) otherwise. Returns the number of fronts, 0 for n = 0, or TN_ERR_NOMEM. */
TN_API int tn_pareto_rank(int n, int m, const double *f, int *rank);

/** Crowding distances (Deb et al. 2002) within one set of n points: the points f[idx[i]] (or
 * f[i] if idx is NULL). dist[i] is, over the objectives, the sum of the gap between the i-th
 * point's two neighbours along that objective divided by the objective's range in the set;
 * the extreme points of any objective get INFINITY, as do all points of a set of one or two.
 * An objective with zero range adds nothing (and marks no extremes). Returns 0 or
 * TN_ERR_NOMEM. */
TN_API int tn_pareto_crowding(int n, int m, const double *f, const int *idx, double *dist);

/** Crowding distances within each front: crowd[i] is the tn_pareto_crowding distance of point
 * i among the points of its rank (rank[i] >= 0, from tn_pareto_rank or
 * tn_pareto_rank_constrained), each front taken in index order. Returns 0 or TN_ERR_NOMEM. */
TN_API int tn_pareto_crowding_fronts(int n, int m, const double *f, const int *rank, double *crowd);

/** Writes the indices (ascending) of the non-dominated points into idx (room for n) and
 * returns their number, or TN_ERR_NOMEM. With unique nonzero only the first of identical
 * objective vectors is kept. */
TN_API int tn_pareto_nondominated(int n, int m, const double *f, int unique, int *idx);

/** The exact hypervolume dominated by the n points and bounded by the reference point ref
 * (m entries); see the top of this header for the algorithms. 0 for an empty set. Returns
 * NaN if m < 1 or on no memory. */
TN_API double tn_pareto_hv(int n, int m, const double *f, const double *ref);

/** Picks k points spread along a front, meant for 2-D fronts: sorts the n points on the first
 * objective (ties on the next objectives, then the index) and takes k evenly spaced positions
 * of that order, always both ends, rounded to the nearest; the picks are distinct. Writes
 * their indices, in the order of the first objective, into idx (room for min(k, n)) and
 * returns their number (n if k >= n; the point with the least first objective if k = 1), or
 * TN_ERR_NOMEM / TN_ERR_INVALID for k < 0. The caller passes the front it wants spread
 * (tn_pareto_nondominated with unique = 1 gives one). */
TN_API int tn_pareto_spread(int n, int m, const double *f, int k, int *idx);

/* ---- Constrained domination (Deb 2000, "An efficient constraint handling method for
 * genetic algorithms"): a point's total violation v is 0 when it is feasible (a negative v
 * counts as 0, a NaN as +inf); a feasible point dominates an infeasible one, of two infeasible
 * points the smaller violation dominates, and two feasible points compare by Pareto
 * domination. ---- */

/** The total violation of each of n points from their ncon constraint values g (n x ncon,
 * feasible when every g <= 0) into viol (n): the sum of max(0, g), +inf where one is NaN. */
TN_API void tn_pareto_violations(int n, int ncon, const double *g, double *viol);

/** Constrained domination of point a (objectives fa, total violation va) over b: 1 when a
 * dominates b, -1 when b dominates a, 0 when neither (equal violations tie). */
TN_API int tn_pareto_cdominates(int m, const double *fa, double va, const double *fb, double vb);

/** Non-dominated sorting under constrained domination: the feasible points by their Pareto
 * fronts (as tn_pareto_rank), then the infeasible ones, one front per distinct violation, the
 * smallest first. viol (n entries) may be NULL: all feasible, the ranks of tn_pareto_rank.
 * Returns the number of fronts, 0 for n = 0, or TN_ERR_NOMEM. */
TN_API int tn_pareto_rank_constrained(int n, int m, const double *f, const double *viol, int *rank);

#ifdef __cplusplus
}
#endif
#endif
