/* The loader: one valid fixture plugin, and one fixture for each reason to refuse. */
#include <stdio.h>
#include <string.h>

#include <tentacle/instance.h>
#include <tentacle/registry.h>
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
START_TEST(refuses_other_major) { refused("fx_major", "built for plugin ABI 2.0, this core has ABI 1.2 (another major version)"); }
END_TEST
START_TEST(refuses_newer_minor) { refused("fx_minor", "built for plugin ABI 1.9, newer than this core's 1.2"); }
END_TEST
START_TEST(refuses_small_struct) { refused("fx_small", "refused: its descriptor is 24 bytes, smaller than the"); }
END_TEST
START_TEST(refuses_unknown_kind) { refused("fx_kind", "refused: unknown plugin kind 42"); }
END_TEST
START_TEST(refuses_small_ops) { refused("fx_smallops", "has an ops table of 8 bytes, smaller than the"); }
END_TEST
START_TEST(refuses_missing_file) { refused("fx_nonexistent", "refused: cannot be loaded"); }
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
    tcase_add_test(tc, refuses_duplicate_name);
    tcase_add_test(tc, init_failure_is_reported);
    tcase_add_test(tc, scan_skips_refused);
    suite_add_tcase(s, tc);
    return s;
}

TT_MAIN(suite)
