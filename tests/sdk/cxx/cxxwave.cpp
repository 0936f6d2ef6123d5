// A waveform in C++: out = gain * (sin t, cos t, -sin t). Uses the header macros as a C plugin
// does: the option helpers, TN_OPT_END, TN_PLUGIN_DESC_HEAD (positional) and TN_PLUGIN_DEFINE
// with a trailing ';', which gives the entry C linkage.
#include <cmath>
#include <cstddef>

#include <tentacle/waveform.h>

namespace {

struct wave {
    double gain;
    int flip;
};

int setup(void *self, tn_context *ctx, const double *vars) {
    (void)self;
    (void)ctx;
    (void)vars;
    return 0;
}

void eval(const void *self, double t, double out[3]) {
    const wave *w = static_cast<const wave *>(self);
    double g = w->flip ? -w->gain : w->gain;
    out[0] = g * std::sin(t);
    out[1] = g * std::cos(t);
    out[2] = -g * std::sin(t);
}

const tn_option options[] = {
    TN_OPT_DOUBLE_(wave, gain, "gain", "1.5", 0, 10, "rad", "amplitude"),
    TN_OPT_BOOL_(wave, flip, "flip", "false", "negate the wave"),
    TN_OPT_END
};

const tn_design_var design[] = {
    { "f", "Hz", 0.01, 3.0, "frequency (unused)" },
    { "A", "deg", 5.0, 135.0, "amplitude (unused)" },
    { NULL, NULL, 0, 0, NULL },
};

const tn_waveform_ops ops = { sizeof(tn_waveform_ops), setup, eval };

const tn_plugin_desc desc = { TN_PLUGIN_DESC_HEAD, TN_KIND_WAVEFORM, "cxxwave", "1.0.0",
                              "a waveform written in C++", options, sizeof(wave), NULL, NULL,
                              &ops, design, NULL };

} // namespace

TN_PLUGIN_DEFINE(&desc);
