/* The surrogates' OpenBLAS sections on one thread. OpenBLAS's thread count belongs to the
 * process, so concurrent fits (the folds of `tentacle fit --folds` on several threads) must
 * not each save and restore it: one would restore the caller's count while another is still
 * factorising, which then runs on another number of threads and rounds differently. The
 * first section to begin sets one thread and the last to end restores the caller's. */
#ifndef TN_SURROGATE_BLAS_ONE_H
#define TN_SURROGATE_BLAS_ONE_H

/** Begins a section in which OpenBLAS runs on one thread (sections may overlap). */
void tn_blas_one_begin(void);

/** Ends a section; the last one to end restores the thread count found by the first. */
void tn_blas_one_end(void);

#endif
