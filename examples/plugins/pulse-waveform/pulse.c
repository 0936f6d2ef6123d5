/* pulse: an example waveform plugin built out of the tree against the installed SDK.
 *
 * A smooth pulse train: the base rests at 0 and, at the start of every period, makes one
 * pulse up to A that occupies the fraction `width` of the period:
 *
 *   tau = frac(f t),  u = tau / width
 *   theta(t) = A sin^p(pi u)   for tau < width,   0 for the rest of the period
 *
 * p = 2 is the raised cosine A (1 - cos 2 pi u) / 2; the default p = 4 (its square) also
 * has zero acceleration at both ends of the pulse, so that theta is twice continuously
 * differentiable. The rate and the acceleration are analytic:
 *
 *   dtheta/dt   = A S'(u) r,    S'(u)  = p pi s^(p-1) c
 *   d2theta/dt2 = A S''(u) r^2, S''(u) = p pi^2 s^(p-2) ((p-1) c^2 - s^2)
 *
 * with s = sin(pi u), c = cos(pi u) and r = du/dt = f / width.
 *
 * Design variables: f [Hz] and A [deg], as every waveform, and this plugin's own `width`.
 * Option: `power` (p). */
#include <math.h>
#include <stddef.h>

#include <tentacle/plugin.h>
#include <tentacle/waveform.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

typedef struct pulse {
    /* options (set by the core from the option table before init) */
    int power;
    /* the design, set by setup */
    double f, A, width;
} pulse;

static int pulse_setup(void *self, tn_context *ctx, const double *vars)
{
    pulse *s = self;
    /* vars: the design table's order below, in its units */
    if (!(vars[0] > 0.0) || !isfinite(vars[0]))
        return tn_error(ctx, TN_ERR_INVALID, "pulse: f = %g Hz, expected a positive number",
                        vars[0]);
    if (!(vars[2] > 0.0 && vars[2] <= 1.0))
        return tn_error(ctx, TN_ERR_INVALID, "pulse: width = %g, expected a number in (0, 1]",
                        vars[2]);
    s->f = vars[0];
    s->A = vars[1] * (M_PI / 180.0);
    s->width = vars[2];
    return 0;
}

/* s^k for a small non-negative integer k */
static double ipow(double s, int k)
{
    double r = 1.0;
    for (int i = 0; i < k; i++)
        r *= s;
    return r;
}

static void pulse_eval(const void *self, double t, double out[3])
{
    const pulse *s = self;
    double tau = s->f * t;
    tau -= floor(tau);
    if (tau >= s->width) {
        out[0] = out[1] = out[2] = 0.0;
        return;
    }
    const int p = s->power;
    const double u = tau / s->width, r = s->f / s->width;
    const double sn = sin(M_PI * u), cs = cos(M_PI * u);
    const double sp2 = ipow(sn, p - 2);
    out[0] = s->A * sp2 * sn * sn;
    out[1] = s->A * p * M_PI * sp2 * sn * cs * r;
    out[2] = s->A * p * M_PI * M_PI * sp2 * ((p - 1) * cs * cs - sn * sn) * r * r;
}

static const tn_waveform_ops pulse_ops = {
    .struct_size = sizeof(tn_waveform_ops),
    .setup = pulse_setup,
    .eval = pulse_eval,
};

/* f and A first, as every waveform declares them; then this plugin's own variable. */
static const tn_design_var pulse_design[] = {
    { "f", "Hz", 0.01, 3.0, "actuation frequency" },
    { "A", "deg", 5.0, 135.0, "pulse height: the base rests at 0 and rises to A" },
    { "width", "-", 0.1, 0.9, "fraction of the period taken by the pulse" },
    { NULL, NULL, 0, 0, NULL },
};

static const tn_option pulse_options[] = {
    TN_OPT_INT_(pulse, power, "power", "4", 2, 8,
                "p in sin^p: 2 is the raised cosine (C1), 4 and more are C2"),
    TN_OPT_END,
};

static const tn_plugin_desc pulse_desc = {
    TN_PLUGIN_DESC_HEAD,
    .kind = TN_KIND_WAVEFORM,
    .name = "pulse",
    .version = "1.0.0",
    .summary = "smooth pulse train: rests at 0, one sin^p pulse to A over width of the period",
    .options = pulse_options,
    .state_size = sizeof(pulse),
    .init = NULL,
    .fini = NULL,
    .ops = &pulse_ops,
    .design = pulse_design,
};

TN_PLUGIN_DEFINE(&pulse_desc);
