/* The heap's first pages mapped at once (prefault.h). */
#define _DEFAULT_SOURCE
#include <stdint.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <unistd.h>

#include "prefault.h"

void tn_cli_prefault_heap(void) {
#ifdef MADV_POPULATE_WRITE
    long page = sysconf(_SC_PAGESIZE);
    char *lo = sbrk(0);
    void *volatile first = malloc(1); /* volatile: the pair must not be optimised away */
    char *hi = sbrk(0);
    if (page > 0 && lo != (char *)-1 && hi > lo) {
        uintptr_t a = (uintptr_t)lo & ~(uintptr_t)(page - 1);
        madvise((void *)a, (size_t)((uintptr_t)hi - a), MADV_POPULATE_WRITE);
    }
    free(first);
#endif
}
