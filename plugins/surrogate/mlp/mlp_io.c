/* mlp: the network in a model file: its layout, activation and parameters. */
#include <string.h>

#include "mlp.h"

#define MLP_PAYLOAD_VERSION 1

int mlp_net_save(const mlp_net *net, tn_context *ctx, FILE *f)
{
    fprintf(f, "mlp-net %d\nactivation %s\nlayers %d\n", MLP_PAYLOAD_VERSION,
            mlp_activation_names[net->act], net->nl);
    for (int l = 0; l <= net->nl; l++)
        fprintf(f, "size %d\n", net->size[l]);
    if (tn_surr_write_doubles(f, "params", (int)net->np, net->p))
        return tn_error(ctx, TN_ERR_IO, "mlp: write error");
    return 0;
}

int mlp_net_load(mlp_net *net, tn_context *ctx, FILE *f)
{
    int version = 0, nl = 0, act = -1;
    int rc = tn_surr_read_int(f, ctx, "mlp-net", &version);
    if (rc)
        return rc;
    if (version != MLP_PAYLOAD_VERSION)
        return tn_error(ctx, TN_ERR_VERSION, "mlp payload version %d, this plugin reads %d",
                        version, MLP_PAYLOAD_VERSION);
    char word[64];
    rc = tn_surr_read_word(f, ctx, "activation", word, sizeof word);
    if (rc)
        return rc;
    for (int i = 0; mlp_activation_names[i]; i++)
        if (strcmp(word, mlp_activation_names[i]) == 0)
            act = i;
    if (act < 0)
        return tn_error(ctx, TN_ERR_IO, "mlp: unknown activation '%s'", word);
    rc = tn_surr_read_int(f, ctx, "layers", &nl);
    if (rc)
        return rc;
    if (nl < 1 || nl > MLP_MAX_LAYERS)
        return tn_error(ctx, TN_ERR_IO, "mlp: %d layers, expected 1 to %d", nl, MLP_MAX_LAYERS);
    int size[MLP_MAX_LAYERS + 1];
    for (int l = 0; l <= nl; l++) {
        rc = tn_surr_read_int(f, ctx, "size", &size[l]);
        if (rc)
            return rc;
        if (size[l] < 1 || size[l] > 100000)
            return tn_error(ctx, TN_ERR_IO, "mlp: layer %d has %d units", l, size[l]);
    }
    mlp_net tmp;
    rc = mlp_net_alloc(&tmp, nl, size, act);
    if (rc) {
        mlp_net_free(&tmp);
        return tn_error(ctx, rc, "mlp: cannot allocate the network");
    }
    rc = tn_surr_read_doubles(f, ctx, "params", (int)tmp.np, tmp.p);
    if (rc) {
        mlp_net_free(&tmp);
        return rc;
    }
    mlp_net_free(net);
    *net = tmp;
    return 0;
}
