/* tentacle: a study's objectives, resolved once from the model's declared outputs and
 * [study] objectives; the study, the surrogate's targets, the optimizer, fit and the summary
 * all read this one resolution. */
#ifndef TENTACLE_OBJECTIVES_H
#define TENTACLE_OBJECTIVES_H

#include <stddef.h>

#include "tentacle/host/config.h"
#include "tentacle/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The objectives of a study: which of the model's outputs, and in which sense. */
typedef struct tn_objectives {
    int n;                                /* objectives, at least 1 */
    int out[TN_MAX_OUTPUTS];              /* each objective's index among the outputs */
    double sign[TN_MAX_OUTPUTS];          /* minimised value = sign * output: -1 max, +1 min */
    double ref[TN_MAX_OUTPUTS];           /* the hypervolume's reference, minimisation values */
    const char *name[TN_MAX_OUTPUTS];     /* the outputs' declared names and units */
    const char *unit[TN_MAX_OUTPUTS];
    const tn_output_desc *outs;           /* every output of the model */
    int nout;
} tn_objectives;

/** Resolves the objectives from the model's nout outputs and list, a space-separated list of
 * OUTPUT:max / OUTPUT:min ("" or NULL: the outputs' own objective flags). ref (nref values, in
 * the objectives' own units; nref = 0: all zero) is the hypervolume's reference point. An
 * unknown output, a bad sense, a duplicate, an empty selection or a reference of the wrong
 * length is TN_ERR_INVALID with a message naming it and the outputs the model offers. */
TN_API int tn_objectives_resolve(tn_context *ctx, const tn_output_desc *outs, int nout,
                                 const char *list, const double *ref, int nref,
                                 tn_objectives *o);

/** The index of output name among the objectives, or -1. */
TN_API int tn_objectives_find(const tn_objectives *o, const char *name);

/** Writes the unit of a hypervolume reported as scale x the volume in the product of the
 * objectives' units, i.e. that product / scale: one SI unit with its prefix when the product
 * is one ("mW" for mN x cm/s at scale 0.01, "W" for N x m/s at 1), else the product as written
 * ("100 N*m/s" at scale 0.01, "1e-308 mN*cm/s"; "-" units count as 1; "-" when all are). */
TN_API void tn_objectives_hv_unit(const tn_objectives *o, double scale, char *buf, size_t n);

/** Writes "name [unit]" for a declared name and unit, dropping a name's trailing "_xxx" when
 * xxx is the unit without its punctuation ("thrust_mN", "mN" gives "thrust [mN]";
 * "velocity_cms", "cm/s" gives "velocity [cm/s]"); the bare name when the unit is NULL or "". */
TN_API void tn_label(const char *name, const char *unit, char *buf, size_t n);

/** Writes the name without the unit suffix tn_label drops ("thrust" for thrust_mN, mN). */
TN_API void tn_label_stem(const char *name, const char *unit, char *buf, size_t n);

#ifdef __cplusplus
}
#endif
#endif
