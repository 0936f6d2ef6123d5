/* Bad input refused quickly and clearly, exit 2, the output folder untouched: sampler sizes
 * out of range (no crash), files that are not regular or too large, control characters in
 * --set, two -c files, NUL bytes, empty files, junk after a section, points a sampler places
 * outside the unit cube; an interrupt stops configuration parsing and plotting; parsing is
 * linear in the number of keys. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <tentacle/host/config.h>
#include <tentacle/host/report.h>

#include "testutil.h"

#define FAULTS "--plugin-path " TN_TEST_FIXTURE_DIR "/faults"

/* Runs tentacle with args; returns the exit status, stderr in *err (malloc'd). */
static int tentacle(const char *args, char **err) {
    char cmd[8192];
    snprintf(cmd, sizeof cmd, "%s %s", TN_TEST_BIN, args);
    return tt_run(cmd, NULL, err);
}

/* Expects exit status want and msg in stderr. */
static void expect(const char *args, int want, const char *msg) {
    char *err = NULL;
    int rc = tentacle(args, &err);
    ck_assert_msg(rc == want && err && strstr(err, msg), "%s: exit %d (expected %d): %s", args, rc, want, err);
    free(err);
}

/* 6: sampler sizes out of range: a message, exit 2, and no folder. */
START_TEST(sampler_sizes_refused) {
    const char *dir = tt_tmpdir("in_sizes");
    char d[1100], args[2400];
    snprintf(d, sizeof d, "%s/out", dir);
    const char *cases[][2] = {
        { "doe --set sampler.levels=101", "[sampler] factorial: its count is -1 for 4 design variables: out of range, expected 1 to 1e8 points" },
        { "run --set sampler.levels=10000", "[sampler] factorial: its count is -1 for 4 design variables" },
        { "doe --set waveform.plugin=ramp --set sampler.levels=40", "[sampler] factorial: its count is -1 for 5 design variables" },
        { "run --set waveform.plugin=ramp --set sampler.levels=40", "[sampler] factorial: its count is -1 for 5 design variables" },
        { "doe " FAULTS " --set sampler.plugin=fx-sampler --set sampler.count=0", "[sampler] fx-sampler: its count is 0 for 4 design variables" },
        { "run " FAULTS " --set sampler.plugin=fx-sampler --set sampler.count=-3", "[sampler] fx-sampler: its count is -3 for 4 design variables" },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        snprintf(args, sizeof args, "%s -o %s", cases[i][0], d);
        expect(args, 2, cases[i][1]);
        ck_assert_msg(access(d, F_OK) != 0, "%s: the folder was made", args);
    }
}
END_TEST

/* 15: a point outside the unit cube is refused, naming the plugin. */
START_TEST(sampler_outside_cube_refused) {
    const char *dir = tt_tmpdir("in_cube");
    char args[2400];
    snprintf(args, sizeof args, "doe " FAULTS " --set sampler.plugin=fx-sampler --set sampler.outside=2 -o %s/out", dir);
    expect(args, 2, "[sampler] fx-sampler placed point 3 outside the unit cube (l = 1.5, expected 0 to 1): the plugin is faulty");
}
END_TEST

/* 7: files that are not regular or too large are refused at once. */
START_TEST(special_and_huge_files_refused) {
    expect("config -c /dev/zero", 2, "configuration '/dev/zero' is a character device, not a regular file");
    expect("config -c /tmp", 2, "configuration '/tmp' is a folder, not a regular file");
    const char *dir = tt_tmpdir("in_huge");
    char p[1200], args[2400];
    snprintf(p, sizeof p, "%s/huge.ini", dir);
    ck_assert_int_eq(tt_write_file(p, "[study]\n"), 0);
    ck_assert_int_eq(truncate(p, (off_t)(16L << 20) + 1), 0);
    snprintf(args, sizeof args, "config -c %s", p);
    expect(args, 2, "bytes, more than the limit of 16777216 bytes");
    /* study.ini or history.csv pointing at /dev/zero */
    const char *st = tt_copy_study("in_zero");
    char d[1100];
    snprintf(d, sizeof d, "%s", st);
    snprintf(p, sizeof p, "%s/history.csv", d);
    unlink(p);
    ck_assert_int_eq(symlink("/dev/zero", p), 0);
    snprintf(args, sizeof args, "report %s", d);
    expect(args, 2, "history.csv' is a character device, not a regular file");
    snprintf(args, sizeof args, "plot %s", d);
    expect(args, 2, "history.csv' is a character device, not a regular file");
    snprintf(p, sizeof p, "%s/study.ini", d);
    unlink(p);
    ck_assert_int_eq(symlink("/dev/zero", p), 0);
    snprintf(args, sizeof args, "doe --resume -o %s", d);
    expect(args, 2, "study.ini' is a character device, not a regular file");
    /* 16: a study.ini that is a folder says so */
    unlink(p);
    ck_assert_int_eq(mkdir(p, 0777), 0);
    expect(args, 2, "study.ini' is a folder, not a regular file");
}
END_TEST

/* 12: control characters in a --set value. */
START_TEST(control_characters_refused) {
    expect("config --set 'study.output=foo\n[model]\nt_end = 5'", 2,
           "--set #1 [study] output: the value holds a control character (code 10 at offset 16)");
    expect("config --set \"$(printf 'model.t_end=2\\t0')\"", 2, "(code 9 at offset 13)");
}
END_TEST

/* 16: an unknown key of a core section points at a command that exists. */
START_TEST(core_section_hint) {
    expect("config --set study.plugin=x", 2,
           "--set #1: [study] plugin = x: unknown key for [study] (`tentacle config` prints its keys)");
}
END_TEST

/* 13: two -c files are refused. */
START_TEST(two_config_files_refused) {
    expect("config -c " TN_TEST_SOURCE_DIR "/../examples/studies/quick.ini -c " TN_TEST_SOURCE_DIR "/../examples/studies/quick.ini",
           2, "a configuration file is already given (-c '");
}
END_TEST

/* 14: NUL bytes, empty files, junk after a section; a --set value's blanks dropped at both ends. */
START_TEST(malformed_lines_refused) {
    const char *dir = tt_tmpdir("in_lines");
    char p[1200], args[2400];
    snprintf(p, sizeof p, "%s/nul.ini", dir);
    FILE *f = fopen(p, "wb");
    fwrite("[model]\nt_end = 2\0 0\n", 1, 21, f);
    fclose(f);
    snprintf(args, sizeof args, "config -c %s", p);
    expect(args, 2, "nul.ini:2: a NUL byte: a configuration is text");
    snprintf(p, sizeof p, "%s/empty.ini", dir);
    ck_assert_int_eq(tt_write_file(p, "\n  \n"), 0);
    snprintf(args, sizeof args, "config -c %s", p);
    expect(args, 2, "empty.ini:1: the file is empty");
    snprintf(p, sizeof p, "%s/junk.ini", dir);
    ck_assert_int_eq(tt_write_file(p, "[model] junk\nt_end = 2\n"), 0);
    snprintf(args, sizeof args, "config -c %s", p);
    expect(args, 2, "junk.ini:1: text after the section's ']'");
    /* a study folder whose study.ini is empty: fit says so instead of using the built-in one */
    const char *st = tt_copy_study("in_emptyini");
    snprintf(p, sizeof p, "%s/study.ini", st);
    ck_assert_int_eq(tt_write_file(p, ""), 0);
    snprintf(args, sizeof args, "fit %s", st);
    expect(args, 2, "study.ini:1: the file is empty");
    char *out = NULL;
    snprintf(args, sizeof args, "%s config --set 'design.l= 0.1 0.5 ' | grep -A3 '^\\[design\\]' | grep '^l ='", TN_TEST_BIN);
    ck_assert_int_eq(tt_run(args, &out, NULL), 0);
    ck_assert_str_eq(out, "l = 0.1 0.5\n");
    free(out);
}
END_TEST

/* 8: an interrupt stops the configuration's parsing and the plotting, with their own status. */
START_TEST(interrupt_stops_parsing_and_plotting) {
    tn_context *ctx = tn_context_new(1);
    tn_config *cfg = tn_config_new();
    tn_set_interrupted(1);
    ck_assert_int_eq(tn_config_read_string(cfg, ctx, "x.ini", "[study]\nseed = 1\n"), TN_ERR_INTERRUPTED);
    ck_assert_str_eq(tn_errmsg(ctx), "x.ini:1: interrupted while reading the configuration");
    const char *st = tt_copy_study("in_intr");
    ck_assert_int_eq(tn_plot_folder(ctx, st), TN_ERR_INTERRUPTED);
    ck_assert_str_eq(tn_errmsg(ctx), "interrupted while plotting");
    char p[1200];
    snprintf(p, sizeof p, "%s/figures/fig4.png", st);
    ck_assert_int_ne(access(p, F_OK), 0);
    tn_set_interrupted(0);
    tn_config_free(cfg);
    tn_context_free(ctx);
}
END_TEST

/* 9: 300 000 keys parse in linear time (a quadratic parser needs minutes: the case's timeout
 * catches it), and the duplicate is still found, with both lines. */
START_TEST(parsing_is_linear) {
    size_t cap = 300000 * 24 + 64, k = 0;
    char *text = malloc(cap);
    k += (size_t)snprintf(text + k, cap - k, "[extra]\n");
    for (int i = 0; i < 300000; i++) k += (size_t)snprintf(text + k, cap - k, "key%d = %d\n", i, i);
    snprintf(text + k, cap - k, "key7 = again\n");
    tn_context *ctx = tn_context_new(1);
    tn_config *cfg = tn_config_new();
    ck_assert_int_eq(tn_config_read_string(cfg, ctx, "big.ini", text), TN_ERR_INVALID);
    ck_assert_str_eq(tn_errmsg(ctx), "big.ini:300002: [extra] key7 = again: the key is given twice (first at line 9)");
    ck_assert_int_eq(tn_config_count(cfg), 300000);
    /* a syntax error on line 2 is reported without reading the rest */
    memcpy(text, "[a]\nbad\n", 8);
    tn_config *cfg2 = tn_config_new();
    ck_assert_int_eq(tn_config_read_string(cfg2, ctx, "big.ini", text), TN_ERR_INVALID);
    ck_assert_str_eq(tn_errmsg(ctx), "big.ini:2: syntax error: expected '[section]', 'key = value' or a comment");
    ck_assert_int_eq(tn_config_count(cfg2), 0);
    tn_config_free(cfg2);
    tn_config_free(cfg);
    tn_context_free(ctx);
    free(text);
}
END_TEST

static Suite *suite(void) {
    Suite *s = suite_create("input_safety");
    TCase *tc = tcase_create("input_safety");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, sampler_sizes_refused);
    tcase_add_test(tc, sampler_outside_cube_refused);
    tcase_add_test(tc, special_and_huge_files_refused);
    tcase_add_test(tc, control_characters_refused);
    tcase_add_test(tc, two_config_files_refused);
    tcase_add_test(tc, core_section_hint);
    tcase_add_test(tc, malformed_lines_refused);
    tcase_add_test(tc, interrupt_stops_parsing_and_plotting);
    tcase_add_test(tc, parsing_is_linear);
    suite_add_tcase(s, tc);
    return s;
}

TT_MAIN(suite)
