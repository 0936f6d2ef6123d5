/* The true fronts of the problems `tentacle bench optimizers` runs (ZDT1, ZDT2, ZDT3, DTLZ2
 * with three objectives) and `tentacle bench studies` runs (ZDT1, DTLZ2 with two objectives,
 * Branin-Currin, the paper's model), for the fraction of the true (or best known) hypervolume
 * reached. Internal to the commands. */
#ifndef TENTACLE_CLI_BENCH_FRONTS_H
#define TENTACLE_CLI_BENCH_FRONTS_H

/** The front's family: 1, 2, 3 for ZDT1-3, 4 for DTLZ2 (three objectives), 5 for DTLZ2 with
 * two objectives, 6 for Branin-Currin, 7 for the paper's model (built-in configuration). */
enum { TN_FRONT_ZDT1 = 1, TN_FRONT_ZDT2, TN_FRONT_ZDT3, TN_FRONT_DTLZ2, TN_FRONT_DTLZ2_2,
       TN_FRONT_BRANIN_CURRIN, TN_FRONT_PAPER };

/** Branin-Currin's largest hypervolume for the reference point [18, 6] (both minimised), from
 * dense sampling: a 2,000 x 2,000 grid of [0, 1]^2, then four rounds of refinement around the
 * non-dominated points (each a 9 x 9 grid at a quarter of the previous spacing), 4.19 x 10^6
 * non-dominated points: 59.40613 (the rounds gave 59.2798, 59.3754, 59.3989, 59.4047,
 * 59.4061, so the limit is about 59.4066). BoTorch's 59.36 is a coarser sample's. */
#define TN_FRONT_BC_HV 59.40613

/** The paper's model's best known hypervolume of its two objectives (both maximised, in their
 * own units) against [0, 0]: that of docs/data/paper_front.csv, the non-dominated set of the
 * previous best known fronts (the built-in study, nine 1,000-simulation efficient.ini runs: 69,620.14;
 * with the 44 runs of the refine experiments: 69,875.78; with the 90 runs of the experiments
 * with exploit, refine_gaps and refine_starts: 70,236.05), of the built-in study run again and
 * of the 46 runs of issue 18's experiments with the model's features (docs/benchmarks.md,
 * "Fourth round"). */
#define TN_FRONT_PAPER_HV 70409.837179367983

/** Writes npts >= 2 points of the true front into f (npts x nobj) and returns the number
 * written: the non-dominated ones of an even sampling of f1 (ZDT; for ZDT3 fewer than npts),
 * the largest s (s + 1) / 2 <= npts of a triangular grid on the unit sphere's octant (DTLZ2),
 * npts points evenly spaced in angle on the unit circle's quarter (DTLZ2 with two objectives).
 * -1 for npts < 2 or a family without a sampled front (Branin-Currin, the paper's). */
int tn_bench_front(int family, int npts, double *f);

/** The hypervolume of the true front for the reference point ref (minimisation values):
 * analytic when every r_j >= 1 for ZDT1 (r1 r2 - 1/3), ZDT2 (r1 r2 - 2/3), DTLZ2 (r1 r2 r3 -
 * pi/6) and DTLZ2 with two objectives (r1 r2 - pi/4); otherwise, and for ZDT3 always, the
 * exact hypervolume of the sampled front of 10^6 points (2-D) or about 2 x 10^5 (DTLZ2), a
 * lower bound within about 1e-6 (2-D). Branin-Currin: TN_FRONT_BC_HV for ref [18, 6] only;
 * the paper's model: TN_FRONT_PAPER_HV for ref [0, 0] only. NaN otherwise or on failure. */
double tn_bench_true_hv(int family, const double *ref);

#endif
