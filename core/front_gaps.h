/* The gaps of a two-objective front: where the end's refinement searches next. Internal. */
#ifndef TENTACLE_FRONT_GAPS_H
#define TENTACLE_FRONT_GAPS_H

/* The widest untried gap of the non-dominated points of f (n x 2 minimisation values) that are
 * strictly better than ref in both: with the points sorted by the first objective, the gap of
 * neighbours a and b (f[a][0] < f[b][0], f[a][1] > f[b][1]) is the box between them, its corner
 * (f[b][0], f[a][1]) the point a new design must dominate to add to the hypervolume; its area
 * is (f[b][0] - f[a][0]) (f[a][1] - f[b][1]). A gap whose corner is one of the ntried corners
 * (tried, ntried x 2, exact values) is skipped; of equal areas the first in that order wins.
 * Returns 1 with *a, *b (indices into f) and corner[2], or 0 when no untried gap of positive
 * area is left; -1 when out of memory. */
int tn_front_gap_pick(int n, const double *f, const double *ref, int ntried, const double *tried, int *a, int *b,
                      double corner[2]);

#endif
