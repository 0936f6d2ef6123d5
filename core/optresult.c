/* The optimizer result's destructor, and the optional check of an optimizer's options against
 * the problem's shape. */
#include <stddef.h>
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

int tn_optimizer_check(const tn_instance *inst, tn_context *ctx, const tn_problem *shape) {
    const tn_optimizer_ops *ops = inst->ops;
    if (ops->struct_size < offsetof(tn_optimizer_ops, check) + sizeof ops->check || !ops->check) return 0;
    return ops->check(inst->state, ctx, shape);
}
