/* The true fronts of the problems `tentacle bench optimizers` runs (ZDT1, ZDT2, ZDT3, DTLZ2
 * with three objectives), for the fraction of the true hypervolume each optimizer reaches.
 * Internal to the command. */
#ifndef TENTACLE_CLI_BENCH_FRONTS_H
#define TENTACLE_CLI_BENCH_FRONTS_H

/** The front's family: 1, 2, 3 for ZDT1-3, 4 for DTLZ2 (three objectives). */
enum { TN_FRONT_ZDT1 = 1, TN_FRONT_ZDT2, TN_FRONT_ZDT3, TN_FRONT_DTLZ2 };

/** Writes npts >= 2 points of the true front into f (npts x nobj) and returns the number
 * written: the non-dominated ones of an even sampling of f1 (ZDT; for ZDT3 fewer than npts),
 * or the largest s (s + 1) / 2 <= npts of a triangular grid on the unit sphere's octant
 * (DTLZ2). -1 for npts < 2. */
int tn_bench_front(int family, int npts, double *f);

/** The hypervolume of the true front for the reference point ref: analytic when every
 * r_j >= 1 for ZDT1 (r1 r2 - 1/3), ZDT2 (r1 r2 - 2/3) and DTLZ2 (r1 r2 r3 - pi/6);
 * otherwise, and for ZDT3 always, the exact hypervolume of the sampled front of 10^6 points
 * (2-D) or about 2 x 10^5 (DTLZ2), a lower bound within about 1e-6 (2-D). NaN on failure. */
double tn_bench_true_hv(int family, const double *ref);

#endif
