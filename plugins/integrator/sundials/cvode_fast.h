/* Compiled kernels for the CVODE plugin: the serial N_Vector operations, the band matrix
 * operations CVODE calls per step, and a band LU linear solver. Debian's SUNDIALS is built
 * without optimisation (its kernels run at about 20 instructions per element), so these
 * replace the hot ones: same semantics, the same serial vectors and band matrices. */
#ifndef TENTACLE_PLUGIN_CVODE_FAST_H
#define TENTACLE_PLUGIN_CVODE_FAST_H

#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

/* Replaces the operations of a serial vector (and so of every clone of it) with compiled
 * ones; the operations this file does not implement stay SUNDIALS'. */
void cvf_fast_vector_ops(N_Vector v);

/* Replaces zero, copy and scaleaddi of a band matrix (and so of its clones). */
void cvf_fast_band_ops(SUNMatrix A);

/* A direct linear solver for a band matrix made by SUNBandMatrix (storage upper bandwidth
 * mu + ml): LU with partial pivoting in place, as SUNLinSol_Band, compiled. NULL: no memory. */
SUNLinearSolver cvf_band_solver(SUNMatrix A, SUNContext sun);

#endif
