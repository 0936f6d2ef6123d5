/* One OpenBLAS thread for overlapping sections of the surrogates' fits (blas_one.h). */
#include <pthread.h>

#include <cblas.h>

#include "blas_one.h"

static pthread_mutex_t blas_mu = PTHREAD_MUTEX_INITIALIZER;
static int blas_sections, blas_saved;

void tn_blas_one_begin(void)
{
    pthread_mutex_lock(&blas_mu);
    if (blas_sections++ == 0) {
        blas_saved = openblas_get_num_threads();
        openblas_set_num_threads(1);
    }
    pthread_mutex_unlock(&blas_mu);
}

void tn_blas_one_end(void)
{
    pthread_mutex_lock(&blas_mu);
    if (--blas_sections == 0)
        openblas_set_num_threads(blas_saved);
    pthread_mutex_unlock(&blas_mu);
}
