/* The optimizer result's destructor. */
#include <stdlib.h>
#include <string.h>

#include "tentacle/optimizer.h"

void tn_opt_result_free(tn_opt_result *res) {
    if (!res) return;
    free(res->x);
    free(res->f);
    free(res->hv);
    free(res->evals);
    memset(res, 0, sizeof *res);
}
