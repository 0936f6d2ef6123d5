/* What `tentacle bench integrators` is made of: its designs (bench_designs.c) and its rows
 * written as CSV (bench_csv.c). Internal to the command. */
#ifndef TENTACLE_CLI_BENCH_H
#define TENTACLE_CLI_BENCH_H

#include "json_lazy.h"

#include <tentacle/host/runtime.h>

#include "common.h"

#define TN_BENCH_MAX_DESIGNS 64

/** The designs of a bench, in the space's order: every --design (name=value,...), then the
 * rows of --designs FILE.csv (a column per design variable); without either, the eight
 * built-in designs when the space has their variables (l, c, f, A) and they lie in its box,
 * else a Sobol set of eight points of the box (GSL's qrng, the first `seed` points skipped).
 * quick keeps the first two defaults. A value outside the box, a missing or unknown variable
 * or a cell that is not a number is an error naming it (stderr); returns the exit status (0 or
 * 2) and sets *n and *what (a phrase saying where the designs came from). */
int tn_bench_designs(const tn_cli *cli, const tn_space *sp, int quick, int seed,
                     double x[][TN_MAX_DIM], int *n, const char **what);

/** Writes rows (an array of the bench's JSON objects) as CSV to path, through a temporary
 * file renamed at the end: integrator, jacobian, rtol, atol, the design's variables, status,
 * error_<output> for each output name, ref_error_<output>, steps, rhs_evals, jac_evals,
 * wall_s, wall_min_s, wall_max_s, cpu_s, repeats, message. Returns 0, or 1 after printing
 * why it could not write. */
int tn_bench_write_csv(const char *path, json_t *rows, const tn_space *sp, int nout,
                       const char *const *outputs);

#endif
