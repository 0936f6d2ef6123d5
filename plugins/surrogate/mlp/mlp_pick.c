/* threads = 0's choice between two threads and one, epoch by epoch (mlp_pick.h). A virtual
 * machine's cores drift in how fast they hand data to each other, so the faster way is
 * measured, not assumed, and measured again now and then. */
#include "mlp_pick.h"

void mlp_pick_start(mlp_pick *p, const double row_sec[2], int gap, int ntrain)
{
    p->warm = gap > 0 ? 0 : 4;
    p->gap = gap > 0 ? gap : MLP_PROBE;
    for (int k = 0; k < 2; k++)
        p->sec[k] = gap > 0 ? row_sec[k] * ntrain : 0;
    p->probe_at = p->warm ? p->warm - 1 + p->gap : p->gap;
}

int mlp_pick_two(const mlp_pick *p, int e)
{
    if (e < p->warm)
        return e % 2 == 0;
    int faster = p->sec[1] <= p->sec[0];
    return e == p->probe_at ? !faster : faster;
}

void mlp_pick_timed(mlp_pick *p, int e, int two, double sec)
{
    p->sec[two != 0] = sec;
    if (e != p->probe_at)
        return;
    int slower = two ? p->sec[1] > p->sec[0] : p->sec[0] >= p->sec[1];
    p->gap = slower ? (2 * p->gap < MLP_PROBE_MAX ? 2 * p->gap : MLP_PROBE_MAX) : MLP_PROBE;
    p->probe_at = e + p->gap;
}

int mlp_pick_keep(const mlp_pick *p, int ntrain, double row_sec[2], int *gap)
{
    if (p->sec[0] <= 0 || p->sec[1] <= 0 || ntrain <= 0)
        return 0;
    for (int k = 0; k < 2; k++)
        row_sec[k] = p->sec[k] / ntrain;
    *gap = p->gap;
    return 1;
}
