/* The loader: one valid fixture plugin, and one fixture for each reason to refuse. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <tentacle/host/instance.h>
#include <tentacle/integrator.h>
#include <tentacle/model.h>
#include <tentacle/optimizer.h>
#include <tentacle/sampler.h>
#include <tentacle/surrogate.h>
#include <tentacle/host/registry.h>
#include <tentacle/waveform.h>

#include "testutil.h"

static char path[1024];
static const char *fx(const char *name) {
    snprintf(path, sizeof path, "%s/%s.so", TN_TEST_FIXTURE_DIR, name);
    return path;
}

/* Loads a fixture into a fresh registry and checks the refusal's message. */
static void refused(const char *name, const char *reason) {
    tn_context *ctx = tn_context_new(1);
    tn_registry *reg = tn_registry_new();
    int rc = tn_registry_load(reg, ctx, fx(name));
    ck_assert_int_eq(rc, TN_ERR_PLUGIN);
    ck_assert_int_eq(tn_registry_count(reg), 0);
    ck_assert_msg(strstr(tn_errmsg(ctx), fx(name)) != NULL, "message names the file: %s", tn_errmsg(ctx));
    ck_assert_msg(strstr(tn_errmsg(ctx), reason) != NULL, "expected '%s' in: %s", reason, tn_errmsg(ctx));
    tn_registry_free(reg);
    tn_context_free(ctx);
}

START_TEST(loads_valid_plugin) {
    tn_context *ctx = tn_context_new(1);
    tn_registry *reg = tn_registry_new();
    ck_assert_int_eq(tn_registry_load(reg, ctx, fx("fx_good")), 0);
    ck_assert_int_eq(tn_registry_count(reg), 1);
    const tn_plugin_desc *d = tn_registry_find(reg, TN_KIND_WAVEFORM, "fx-good");
    ck_assert_ptr_nonnull(d);
    ck_assert_ptr_null(tn_registry_find(reg, TN_KIND_MODEL, "fx-good"));
    const char *const kv[] = { "gain", "2.5", NULL };
    tn_instance *in;
    ck_assert_int_eq(tn_instance_create(ctx, d, kv, &in), 0);
    const tn_waveform_ops *ops = in->ops;
    double out[3];
    ops->eval(in->state, 0.5, out);
    tt_assert_close(out[0], 2.5 * sin(0.5), 1e-15);
    tn_instance_free(in);
    tn_registry_free(reg);
    tn_context_free(ctx);
}
END_TEST

START_TEST(refuses_no_entry) { refused("fx_noentry", "refused: no entry symbol 'tn_plugin_entry'"); }
END_TEST
/* The fixtures are built against this core's ABI: fx_major one major up, fx_minor seven minors up. */
START_TEST(refuses_other_major) {
    char want[128];
    snprintf(want, sizeof want, "built for plugin ABI %d.0, this core has ABI %d.%d (another major version)",
             TN_ABI_MAJOR + 1, TN_ABI_MAJOR, TN_ABI_MINOR);
    refused("fx_major", want);
}
END_TEST
START_TEST(refuses_newer_minor) {
    char want[128];
    snprintf(want, sizeof want, "built for plugin ABI %d.%d, newer than this core's %d.%d", TN_ABI_MAJOR,
             TN_ABI_MINOR + 7, TN_ABI_MAJOR, TN_ABI_MINOR);
    refused("fx_minor", want);
}
END_TEST
START_TEST(refuses_small_struct) { refused("fx_small", "refused: its descriptor is 24 bytes, smaller than the"); }
END_TEST
START_TEST(refuses_unknown_kind) { refused("fx_kind", "refused: unknown plugin kind 42"); }
END_TEST
START_TEST(refuses_small_ops) { refused("fx_smallops", "refused: waveform plugin 'fx-smallops' has an ops table of 8 bytes, smaller than the 24 bytes of ABI 2.0"); }
END_TEST
START_TEST(refuses_missing_file) { refused("fx_nonexistent", "refused: cannot be loaded"); }
END_TEST

/* The whole message of a refusal: "FILE: refused: REASON". */
static void refused_exactly(const char *name, const char *reason) {
    tn_context *ctx = tn_context_new(1);
    tn_registry *reg = tn_registry_new();
    ck_assert_int_eq(tn_registry_load(reg, ctx, fx(name)), TN_ERR_PLUGIN);
    ck_assert_int_eq(tn_registry_count(reg), 0);
    char want[2200];
    snprintf(want, sizeof want, "%s: refused: %s", fx(name), reason);
    ck_assert_str_eq(tn_errmsg(ctx), want);
    tn_registry_free(reg);
    tn_context_free(ctx);
}

START_TEST(refuses_null_required_ops) {
    refused_exactly("fx_nulleval", "waveform plugin 'fx-nulleval' has no required op 'eval' (NULL in its ops table)");
    refused_exactly("fx_nullsetup", "waveform plugin 'fx-nullsetup' has no required op 'setup' (NULL in its ops table)");
    refused_exactly("fx_nullrhs", "model plugin 'fx-nullrhs' has no required op 'rhs' (NULL in its ops table)");
    refused_exactly("fx_nullfinish", "model plugin 'fx-nullfinish' has no required op 'finish' (NULL in its ops table)");
    refused_exactly("fx_nullload", "surrogate plugin 'fx-nullload' has no required op 'load' (NULL in its ops table)");
    refused_exactly("fx_nullsolve", "integrator plugin 'fx-nullsolve' has no required op 'solve' (NULL in its ops table)");
    refused_exactly("fx_nooutputs", "model plugin 'fx-nooutputs' has n_outputs = 0, outside [1, 8]");
    refused_exactly("fx_seriesonly", "model plugin 'fx-seriesonly' has series without series_columns (give both or neither)");
}
END_TEST

/* Option tables are checked at load: the plugin is refused, and the message says whose fault. */
START_TEST(refuses_faulty_option_tables) {
#define FAULTY "has a faulty option table (a fault of the plugin, not of the configuration): "
    refused_exactly("fx_baddefault", "waveform plugin 'fx-baddefault' " FAULTY "option 'gain' has the default '5': expected a finite number in [0, 2]");
    refused_exactly("fx_badparse", "waveform plugin 'fx-badparse' " FAULTY "option 'fail' has the default 'maybe': expected a boolean (true or false)");
    refused_exactly("fx_dupoption", "waveform plugin 'fx-dupoption' " FAULTY "option 'gain' is declared twice");
    refused_exactly("fx_badoffset", "waveform plugin 'fx-badoffset' " FAULTY "option 'gain' writes bytes 0 to 8, outside the state of 4 bytes");
#undef FAULTY
}
END_TEST

/* The registry remembers refusals; `tentacle plugins` lists them, and a study naming a refused
 * plugin says why it is unavailable (exit 2, no signal). */
START_TEST(refusals_are_reported) {
    tn_context *ctx = tn_context_new(1);
    tn_context_set_log(ctx, NULL, NULL, TN_LOG_ERROR);
    tn_registry *reg = tn_registry_new();
    tn_registry_scan(reg, ctx, TN_TEST_FIXTURE_DIR);
    const char *why = tn_registry_refusal(reg, TN_KIND_WAVEFORM, "fx-baddefault");
    ck_assert_ptr_nonnull(why);
    char want[2200];
    snprintf(want, sizeof want, "%s: refused: waveform plugin 'fx-baddefault' has a faulty option table (a fault of the plugin, not of the configuration): option 'gain' has the default '5': expected a finite number in [0, 2]",
             fx("fx_baddefault"));
    ck_assert_str_eq(why, want);
    ck_assert_ptr_null(tn_registry_refusal(reg, TN_KIND_MODEL, "fx-baddefault"));
    ck_assert_ptr_null(tn_registry_refusal(reg, TN_KIND_WAVEFORM, "fx-none"));
    int kind;
    const char *name, *file;
    int nofile = 0;
    for (int i = 0; i < tn_registry_refused_count(reg); i++) {
        tn_registry_refused_at(reg, i, &kind, &name, &file);
        if (!name) nofile++;
    }
    ck_assert_int_eq(nofile, 2); /* fx_noentry.so, and fx_small.so whose descriptor is too small to read */
    tn_registry_free(reg);
    tn_context_free(ctx);

    char cmd[4096], *out = NULL, *err = NULL;
    snprintf(cmd, sizeof cmd, "%s plugins --plugin-path %s", TN_TEST_BIN, TN_TEST_FIXTURE_DIR);
    ck_assert_int_eq(tt_run(cmd, &out, &err), 0);
    char line[2300];
    snprintf(line, sizeof line, "\nREFUSED (not loaded)\n");
    ck_assert_msg(strstr(out, line) != NULL, "%s", out);
    snprintf(line, sizeof line, "\n  %s\n", want);
    ck_assert_msg(strstr(out, line) != NULL, "%s", out);
    free(out);
    free(err);

    snprintf(cmd, sizeof cmd, "%s plugins fx-baddefault --plugin-path %s", TN_TEST_BIN, TN_TEST_FIXTURE_DIR);
    ck_assert_int_eq(tt_run(cmd, &out, &err), 2);
    snprintf(line, sizeof line, "\ntentacle: plugin 'fx-baddefault' is unavailable: %s\n", want);
    ck_assert_msg(strlen(err) > strlen(line) && strcmp(err + strlen(err) - strlen(line), line) == 0,
                  "the last line of stderr: %s", err); /* after the scan's warnings */
    free(out);
    free(err);

    snprintf(cmd, sizeof cmd, "%s simulate --plugin-path %s --set waveform.plugin=fx-baddefault l=0.4 c=0.4 f=0.5 A=60",
             TN_TEST_BIN, TN_TEST_FIXTURE_DIR);
    ck_assert_int_eq(tt_run(cmd, &out, &err), 2);
    snprintf(line, sizeof line, "waveform plugin 'fx-baddefault' is unavailable: %s", want);
    ck_assert_msg(strstr(err, line) != NULL, "%s", err);
    free(out);
    free(err);
}
END_TEST

/* The 2.0 layouts are frozen: these sizes (LP64) are what every 2.x core accepts at least. */
START_TEST(frozen_min_sizes) {
    ck_assert_uint_eq(sizeof(void *), 8);
    ck_assert_uint_eq(TN_PLUGIN_DESC_MIN_SIZE, 88);
    ck_assert_uint_eq(tn_kind_ops_min_size(TN_KIND_MODEL), 88);
    ck_assert_uint_eq(tn_kind_ops_min_size(TN_KIND_WAVEFORM), 24);
    ck_assert_uint_eq(tn_kind_ops_min_size(TN_KIND_INTEGRATOR), 16);
    ck_assert_uint_eq(tn_kind_ops_min_size(TN_KIND_SAMPLER), 24);
    ck_assert_uint_eq(tn_kind_ops_min_size(TN_KIND_SURROGATE), 40);
    ck_assert_uint_eq(tn_kind_ops_min_size(TN_KIND_OPTIMIZER), 16);
    ck_assert_uint_eq(tn_kind_ops_min_size(99), 0);
    ck_assert_uint_eq(TN_MODEL_OPS_MIN_SIZE, offsetof(tn_model_ops, series) + sizeof(void *));
    ck_assert_uint_ge(sizeof(tn_model_ops), TN_MODEL_OPS_MIN_SIZE);
}
END_TEST

/* The model ops table of a later minor as the test sees it: the 2.0 layout and one op. */
typedef struct next_model_ops {
    size_t struct_size;
    char v2_0[TN_MODEL_OPS_MIN_SIZE - sizeof(size_t)];
    int (*fx_extra)(void *self);
} next_model_ops;

static const tn_model_ops *load_abi_fixture_minor(tn_context *ctx, tn_registry *reg, const char *name, const char *plugin,
                                                 unsigned minor) {
    char p[1100];
    snprintf(p, sizeof p, "%s/abi/%s.so", TN_TEST_FIXTURE_DIR, name);
    ck_assert_msg(tn_registry_load(reg, ctx, p) == 0, "%s", tn_errmsg(ctx));
    const tn_plugin_desc *d = tn_registry_find(reg, TN_KIND_MODEL, plugin);
    ck_assert_ptr_nonnull(d);
    ck_assert_uint_eq(d->abi_major, 2);
    ck_assert_uint_eq(d->abi_minor, minor);
    return d->ops;
}

static const tn_model_ops *load_abi_fixture(tn_context *ctx, tn_registry *reg, const char *name, const char *plugin) {
    return load_abi_fixture_minor(ctx, reg, name, plugin, 0);
}

/* A plugin built against the frozen 2.0 headers loads; the core's TN_HAS_OP sees its optional
 * ops as absent and a later op as absent too, without reading past its table. */
START_TEST(loads_plugin_built_for_2_0) {
    tn_context *ctx = tn_context_new(1);
    tn_registry *reg = tn_registry_new();
    const tn_model_ops *ops = load_abi_fixture(ctx, reg, "fx_abi20", "fx-abi20");
    ck_assert_uint_eq(ops->struct_size, TN_MODEL_OPS_MIN_SIZE);
    ck_assert(TN_HAS_OP(ops, rhs));
    ck_assert(!TN_HAS_OP(ops, jac));
    ck_assert(!TN_HAS_OP(ops, series));
    const next_model_ops *later = (const void *)ops;
    ck_assert(!TN_HAS_OP(later, fx_extra)); /* short-circuits on the size: never reads it */
    double y = 1.5, yd = 0;
    ck_assert_int_eq(ops->rhs(NULL, 0, &y, &yd), 0);
    ck_assert(yd == -3.0);
    tn_registry_free(reg);
    tn_context_free(ctx);
}
END_TEST

/* A plugin built against the last release's headers (2.2, frozen in abi/v2_2) loads: the core
 * sees its 2.1 shape op, and the features op appended in 2.3 as absent, without reading past its
 * table. */
START_TEST(loads_plugin_built_for_2_2) {
    tn_context *ctx = tn_context_new(1);
    tn_registry *reg = tn_registry_new();
    const tn_model_ops *ops = load_abi_fixture_minor(ctx, reg, "fx_abi22", "fx-abi22", 2);
    ck_assert_uint_eq(ops->struct_size, TN_SIZE_THROUGH(tn_model_ops, shape));
    ck_assert_uint_lt(ops->struct_size, sizeof(tn_model_ops));
    ck_assert(TN_HAS_OP(ops, shape));
    ck_assert(!TN_HAS_OP(ops, features));
    double xy[4];
    ck_assert_int_eq(ops->shape(NULL, 0, NULL, 2, xy, NULL), 2);
    ck_assert(xy[2] == 1.0);
    double y = 1.0, yd = 0;
    ck_assert_int_eq(ops->rhs(NULL, 0, &y, &yd), 0);
    ck_assert(yd == -4.0);
    tn_registry_free(reg);
    tn_context_free(ctx);
}
END_TEST

/* A plugin built against the frozen 2.3 headers (the last release's, before 2.4 numbered the
 * core's thread grant) loads: its features op, at the end of its table, is seen, and its call
 * of tn_context_threads resolves. */
START_TEST(loads_plugin_built_for_2_3) {
    tn_context *ctx = tn_context_new(1);
    tn_registry *reg = tn_registry_new();
    const tn_model_ops *ops = load_abi_fixture_minor(ctx, reg, "fx_abi23", "fx-abi23", 3);
    ck_assert_uint_eq(ops->struct_size, TN_SIZE_THROUGH(tn_model_ops, features));
    ck_assert(TN_HAS_OP(ops, features));
    double v[1] = { 0.7 }, u[1] = { -1 };
    ck_assert_int_eq(ops->features(NULL, v, 1, u), 1);
    ck_assert(u[0] == 1.0);
    tn_ode_shape sh;
    memset(&sh, 0, sizeof sh);
    tn_waveform_ref w = { NULL, NULL };
    ck_assert_int_eq(ops->setup(NULL, ctx, v, w, &sh), 0);
    ck_assert_int_eq(sh.neq, 1);
    double y = 1.0, yd = 0;
    ck_assert_int_eq(ops->rhs(NULL, 0, &y, &yd), 0);
    ck_assert(yd == -3.0);
    tn_registry_free(reg);
    tn_context_free(ctx);
}
END_TEST

/* A plugin built with one more op than this core knows (same minor) loads; the core reads only
 * the 2.0 part, and the extra op is there for a core that knows it. */
START_TEST(loads_plugin_with_a_newer_op) {
    tn_context *ctx = tn_context_new(1);
    tn_registry *reg = tn_registry_new();
    const tn_model_ops *ops = load_abi_fixture(ctx, reg, "fx_abinext", "fx-abinext");
    ck_assert_uint_eq(ops->struct_size, TN_MODEL_OPS_MIN_SIZE + sizeof(void *));
    const next_model_ops *later = (const void *)ops;
    ck_assert(TN_HAS_OP(later, fx_extra));
    ck_assert_int_eq(later->fx_extra(NULL), 42);
    double y = 1.0, yd = 0;
    ck_assert_int_eq(ops->rhs(NULL, 0, &y, &yd), 0);
    ck_assert(yd == -3.0);
    tn_registry_free(reg);
    tn_context_free(ctx);
}
END_TEST

START_TEST(refuses_duplicate_name) {
    tn_context *ctx = tn_context_new(1);
    tn_registry *reg = tn_registry_new();
    char good[1024];
    snprintf(good, sizeof good, "%s", fx("fx_good"));
    ck_assert_int_eq(tn_registry_load(reg, ctx, good), 0);
    ck_assert_int_eq(tn_registry_load(reg, ctx, fx("fx_dup")), TN_ERR_PLUGIN);
    ck_assert_int_eq(tn_registry_count(reg), 1);
    char want[2200];
    snprintf(want, sizeof want, "%s: refused: a waveform plugin named 'fx-good' is already loaded from %s", fx("fx_dup"), good);
    ck_assert_str_eq(tn_errmsg(ctx), want);
    tn_registry_free(reg);
    tn_context_free(ctx);
}
END_TEST

START_TEST(init_failure_is_reported) {
    tn_context *ctx = tn_context_new(1);
    tn_registry *reg = tn_registry_new();
    ck_assert_int_eq(tn_registry_load(reg, ctx, fx("fx_good")), 0);
    const char *const kv[] = { "fail", "true", NULL };
    tn_instance *in = NULL;
    ck_assert_int_eq(tn_instance_create(ctx, tn_registry_find(reg, TN_KIND_WAVEFORM, "fx-good"), kv, &in), TN_ERR_INVALID);
    ck_assert_ptr_null(in);
    ck_assert_str_eq(tn_errmsg(ctx), "waveform plugin 'fx-good' failed to initialise: fail = true: this fixture was told to fail");
    tn_registry_free(reg);
    tn_context_free(ctx);
}
END_TEST

/* Scanning the fixture folder loads the valid one (the duplicate comes after it in name order
 * and is refused with a warning), and refuses the rest without stopping. */
START_TEST(scan_skips_refused) {
    tn_context *ctx = tn_context_new(1);
    tn_context_set_log(ctx, NULL, NULL, TN_LOG_ERROR);
    tn_registry *reg = tn_registry_new();
    int n = tn_registry_scan(reg, ctx, TN_TEST_FIXTURE_DIR);
    ck_assert_int_eq(n, 1);
    const char *file;
    const tn_plugin_desc *d = tn_registry_at(reg, 0, &file);
    /* fx_dup.so sorts before fx_good.so: the first match in name order wins. */
    ck_assert_str_eq(d->name, "fx-good");
    tn_registry_free(reg);
    tn_context_free(ctx);
}
END_TEST

/* A folder named twice in the search path (as --plugin-path and as the build tree's, say) is
 * scanned once, however it is spelt: its files are not offered again, so none is refused as a
 * duplicate of itself. */
START_TEST(same_folder_scanned_once) {
    tn_context *ctx = tn_context_new(1);
    tn_context_set_log(ctx, NULL, NULL, TN_LOG_ERROR);
    tn_registry *once = tn_registry_new(), *twice = tn_registry_new();
    const char *one[] = { TN_TEST_FIXTURE_DIR "/models" };
    const char *three[] = { TN_TEST_FIXTURE_DIR "/models", TN_TEST_FIXTURE_DIR "/models/.",
                            TN_TEST_FIXTURE_DIR "/models" };
    ck_assert_int_eq(tn_registry_load_search_path(once, ctx, one, 1), 0);
    ck_assert_int_eq(tn_registry_load_search_path(twice, ctx, three, 3), 0);
    ck_assert_int_eq(tn_registry_refused_count(twice), tn_registry_refused_count(once));
    ck_assert_int_eq(tn_registry_count(twice), tn_registry_count(once));
    ck_assert_ptr_nonnull(tn_registry_find(twice, TN_KIND_MODEL, "fx-decay"));
    tn_registry_free(once);
    tn_registry_free(twice);
    tn_context_free(ctx);
}
END_TEST

static Suite *suite(void) {
    Suite *s = suite_create("loader");
    TCase *tc = tcase_create("loader");
    tcase_add_test(tc, loads_valid_plugin);
    tcase_add_test(tc, refuses_no_entry);
    tcase_add_test(tc, refuses_other_major);
    tcase_add_test(tc, refuses_newer_minor);
    tcase_add_test(tc, refuses_small_struct);
    tcase_add_test(tc, refuses_unknown_kind);
    tcase_add_test(tc, refuses_small_ops);
    tcase_add_test(tc, refuses_missing_file);
    tcase_add_test(tc, refuses_null_required_ops);
    tcase_add_test(tc, frozen_min_sizes);
    tcase_add_test(tc, refuses_faulty_option_tables);
    tcase_add_test(tc, refusals_are_reported);
    tcase_add_test(tc, loads_plugin_built_for_2_0);
    tcase_add_test(tc, loads_plugin_built_for_2_2);
    tcase_add_test(tc, loads_plugin_built_for_2_3);
    tcase_add_test(tc, loads_plugin_with_a_newer_op);
    tcase_add_test(tc, refuses_duplicate_name);
    tcase_add_test(tc, init_failure_is_reported);
    tcase_add_test(tc, scan_skips_refused);
    tcase_add_test(tc, same_folder_scanned_once);
    suite_add_tcase(s, tc);
    return s;
}

TT_MAIN(suite)
