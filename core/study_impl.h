/* The study's internals, shared by study.c (the loop) and study_final.c (the end). Internal. */
#ifndef TENTACLE_STUDY_IMPL_H
#define TENTACLE_STUDY_IMPL_H

#include "json_lazy.h"

#include <tentacle/optimizer.h>
#include <tentacle/host/study.h>
#include <tentacle/host/surr.h>

typedef struct hist_row {
    int iteration;
    int samples;
    double hv, delta, train_loss, val_loss;
    int epochs;
    double wall_s;
    int added;                        /* designs new to the store in this iteration's batch; -1: no batch */
} hist_row;

typedef struct study {
    const tn_runtime *rt;
    tn_context *ctx;
    const char *dir;
    const tn_space *sp;
    const tn_active_opts *ao;
    tn_evaluator *ev;
    tn_store *st;
    const tn_output_desc *outs;
    int nout;
    int nobj;                         /* the objectives: outputs with objective != 0 */
    int obj[TN_MAX_OUTPUTS];
    double sign[TN_MAX_OUTPUTS];      /* minimised value = sign * output */
    const char *objname[TN_MAX_OUTPUTS];
    const tn_objectives *O;           /* the runtime's resolution; the three above copy it */
    const tn_constraints *C;          /* the runtime's constraints (C->n = 0: none) */
    int ny;                           /* the surrogate's outputs: the objectives, then the
                                       * constrained outputs that are no objective */
    int ycol[TN_MAX_OUTPUTS];         /* each surrogate output's index among the outputs */
    const char *yname[TN_MAX_OUTPUTS];
    int ccol[TN_MAX_OUTPUTS];         /* each constraint's surrogate output */
    char hv_unit[128];                /* hv_scale x the objectives' units */
    hist_row *hist;
    int niter, caphist;
    tn_surr *surr;                    /* the last fit */
    double *tx, *ty;                  /* its training set: tn x dim designs, tn x nobj outputs */
    int tn;
    tn_opt_result front;              /* the last front (minimisation values) */
    char stop_reason[256];
    long failed;
    double t0;
} study;

/* Predicts a batch of designs as the optimizer's minimisation objectives. */
int tn_study_objectives(void *user, int n, const double *x, double *f, double *grad);

/* study_con.c: the surrogate's outputs (S->ny, ycol, yname, ccol) from the objectives and the
 * constraints. */
void tn_study_columns(study *S);

/* Predicts a batch of designs as the optimizer's constraint values g (n x C->n, <= 0 met);
 * grad (n x C->n x dim) may be NULL. A tn_batch_fn with user = the study. */
int tn_study_constraints(void *user, int n, const double *x, double *g, double *grad);

/* Keeps the points of r that the surrogate predicts feasible (all, without constraints), in
 * their order; none kept leaves r as it was. *nfeas gets the number predicted feasible. */
int tn_study_keep_feasible(study *S, tn_opt_result *r, int *nfeas);

/* The end of a study: verification, polish, pareto.csv, summary.json, sweeps.csv. */
int tn_study_finish(study *S);

/* study_refine.c: [active] refine against the study before anything is written: refuses
 * [study] constraints, and bobyqa with fewer than 2 free variables (TN_ERR_INVALID, naming the
 * key). 0 when refine = 0. */
int tn_study_refine_check(const study *S);

/* study_refine.c: [active] refine = N: for each objective j, up to N simulations of a local
 * NLopt search of that objective alone on the model, from the best successful sample of the
 * iterations before tag0 + j, stored under iteration tag0 + j. have[j] = 1 when objective j
 * was searched, with its best design in x + j * dim and its result in res[j] (the start's
 * when nothing beat it); report (may be NULL) gets one object per search. Nothing when
 * refine = 0. 0, or the store's error, TN_ERR_INTERRUPTED. */
int tn_study_refine(study *S, int tag0, double *x, tn_sim_result *res, int *have, json_t *report);

/* With a warm-starting surrogate (tn_surr_warm_start): keeps iteration k's fitted model in the
 * store; loads iteration k's model back into S->surr (resuming after k). Else both do nothing. */
int tn_study_warm_save(study *S, int k);
int tn_study_warm_load(study *S, int k);

#endif
