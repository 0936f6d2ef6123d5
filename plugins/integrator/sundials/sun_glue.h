/* What the CVODE and ARKODE integrators share: the bridge from SUNDIALS' callbacks to a
 * tn_ode (right-hand side, Jacobians dense and banded, error messages), the choice of the
 * Newton matrix, the SUNDIALS context and the release of the objects kept across solves. Each integrator's state starts with a tn_sun_glue and passes itself as the
 * SUNDIALS user data. Internal to the sundials plugin. */
#ifndef TN_SUN_GLUE_H
#define TN_SUN_GLUE_H

#include <math.h>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include <tentacle/integrator.h>

enum { JAC_DQ_DENSE = 0, JAC_DQ_BAND = 1, JAC_ANALYTIC = 2, JAC_ANALYTIC_BAND = 3, JAC_AUTO = 4 };

/* The choices of the `jacobian` option, in the order of the enum, and its help. */
extern const char *const tn_sun_jac_choices[];
#define TN_SUN_JAC_HELP                                                                     \
    "Newton matrix: difference quotient (dense or banded), the model's analytic Jacobian "  \
    "(dense, or restricted to the model's band), or auto: analytic-band, else analytic, "   \
    "else dq-dense, as the model allows. dq-band differences columns in groups, so it is "  \
    "only right when the whole Jacobian lies in the band (tentacle's does not: its means "   \
    "come out wrong)"


typedef struct tn_sun_glue {
    const tn_ode *ode;  /* the current solve */
    int rhs_status;     /* a fatal status the model returned, for the message */
    int neq, mu, ml;    /* size and band of the SUNDIALS objects kept across solves, */
    int nquad, kind;    /* the quadratures their tolerances were set for, the Newton matrix */
    double *scratch;    /* analytic-band: the model's dense Jacobian, neq x neq */
    char msg[512];      /* SUNDIALS' last error message */
} tn_sun_glue;

/* An instance's SUNDIALS context (its init), or TN_ERR_NOMEM with a message naming it. */
int tn_sun_context(tn_context *ctx, const char *name, SUNContext *sun);

/* Frees the SUNDIALS objects an integrator keeps across solves besides its own memory (which
 * the family frees first): the linear solver, the matrix, the state vector and g's scratch,
 * each set to NULL, and forgets what they were made for (tn_sun_reusable is then false). */
void tn_sun_release(tn_sun_glue *g, SUNLinearSolver *LS, SUNMatrix *A, N_Vector *y);

/* auto: the model's analytic Jacobian (restricted to its band when it has one), else the
 * dense difference quotient. */
int tn_sun_jac_kind(int option, const tn_ode *ode);

/* The option shared by the family: the quadratures' absolute tolerance. */
#define TN_SUN_ATOL_Q_HELP                                                                  \
    "absolute tolerance of the model's quadratures, the integrals its means come from "    \
    "(tentacle: Q_T in N s, Q_v in m); 0: atol. At atol 1e-6 a mean thrust under about "     \
    "0.1 mN is known to some ten per cent only"

/* The options every integrator of the family has, for a state S with the fields rtol, atol,
 * atol_q, max_step and max_steps. */
#define TN_SUN_COMMON_OPTS(S)                                                               \
    TN_OPT_DOUBLE_(S, rtol, "rtol", "1e-4", 1e-14, 1, NULL, "relative tolerance"),          \
    TN_OPT_DOUBLE_(S, atol, "atol", "1e-6", 1e-300, 1e10, NULL, "absolute tolerance"),      \
    TN_OPT_DOUBLE_(S, atol_q, "atol_quadrature", "0", 0, 1e10, NULL, TN_SUN_ATOL_Q_HELP),   \
    TN_OPT_DOUBLE_(S, max_step, "max_step", "0", 0, INFINITY, "s", "largest step; 0: no limit"), \
    TN_OPT_INT_(S, max_steps, "max_steps", "1000000", 1, 2000000000,                       \
                "budget of steps for one whole solve")

/* The absolute tolerances of a solve: NULL when the scalar atol serves (atol_q = 0 or no
 * quadratures), else a new vector like `like`: atol for the state, atol_q for the model's
 * last nquad components. The caller destroys it (SUNDIALS keeps its own copy). */
N_Vector tn_sun_abstol(const tn_ode *ode, N_Vector like, double atol, double atol_q);

/* The start of a solve: stats cleared, the glue pointed at the ODE and its messages reset. */
void tn_sun_begin(tn_sun_glue *g, const tn_ode *ode, double t0, tn_integ_stats *stats);

/* The band of the Newton matrix of kind (-1: none, an explicit method): the model's, or the full
 * width when a banded kind meets a model that declares none. */
void tn_sun_band(int kind, const tn_ode *ode, int *mu, int *ml);

/* Refuses an analytic Newton matrix that the model cannot give (kind as tn_sun_jac_kind). */
int tn_sun_check_jac(tn_context *ctx, const char *name, int kind, const tn_ode *ode);

/* Whether the SUNDIALS objects made for the last solve (recorded in g) serve this one. */
int tn_sun_reusable(const tn_sun_glue *g, const tn_ode *ode, int kind, int mu, int ml);

/* Records what the SUNDIALS objects were made for, for tn_sun_reusable. */
void tn_sun_made(tn_sun_glue *g, const tn_ode *ode, int kind, int mu, int ml);

/* The largest step: the smaller of the option and the model's cap; 0 is no limit. */
double tn_sun_hmax(double option, const tn_ode *ode);

/* The SUNDIALS callbacks; user is the integrator's state, which starts with a tn_sun_glue. */
int tn_sun_rhs(realtype t, N_Vector y, N_Vector ydot, void *user);
int tn_sun_jac_dense(realtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *user, N_Vector t1,
                     N_Vector t2, N_Vector t3);
int tn_sun_jac_band(realtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *user, N_Vector t1,
                    N_Vector t2, N_Vector t3);
void tn_sun_errh(int code, const char *module, const char *function, char *msg, void *user);

/* The status and message of a failed solve, freeing flag (SUNDIALS' name of the return flag):
 * the step budget spent, the model's own fatal status, or the solver's failure with its
 * message, each with the time reached. */
int tn_sun_fail(const tn_sun_glue *g, tn_context *ctx, const char *name, char *flag, int budget,
                int model_failed, double t, int max_steps);

/* One family's stepping calls, for tn_sun_march; self is the integrator's state. */
typedef struct tn_sun_stepper {
    long (*steps)(void *self);                    /* steps taken in this solve so far */
    int (*evolve)(void *self, long budget, double tout, double *t); /* to tout; a SUNDIALS flag */
    void (*stats)(void *self, tn_integ_stats *st);
    char *(*flag_name)(const void *self, int flag); /* malloc'd, as SUNDIALS' */
    int too_much_work, rhs_fail, lsetup_fail;     /* the family's flags for those failures */
} tn_sun_stepper;

/* The output loop of a solve: integrates y_vec to each tout in turn, within a budget of
 * max_steps for the whole solve, and calls observe at each; then copies the state into y and
 * fills stats. A failure comes back as tn_sun_fail's status; a nonzero observe stops it. */
int tn_sun_march(void *self, const tn_sun_stepper *sp, tn_context *ctx, const char *name,
                 int max_steps, N_Vector y_vec, double *y, int nout, const double *tout,
                 tn_ode_observer observe, void *obs_user, tn_integ_stats *stats);

/* The descriptors of the family, defined in cvode.c and arkode.c. */
extern const tn_plugin_desc tn_cvode_bdf_desc, tn_cvode_adams_desc;
extern const tn_plugin_desc tn_arkode_erk_desc, tn_arkode_dirk_desc;

#endif
