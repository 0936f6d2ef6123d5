/* One simulation, seen: the models' shape op on cases with a known answer, simulate --plot
 * and --animate (files, the GIF's frames and loop), a model without a shape op, and the
 * refusals of bad input with nothing written. */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <tentacle/host/sim.h>

#include "testutil.h"

#define BIN TN_TEST_BIN
#define FAULTS " --plugin-path " TN_TEST_FIXTURE_DIR "/faults"
#define PI 3.14159265358979323846

static tn_runtime *open_rt(tn_context *ctx, const char *set1, const char *set2) {
    const char *paths[] = { TN_TEST_PLUGIN_DIR, TN_TEST_FIXTURE_DIR "/faults" };
    const char *sets[2] = { set1, set2 };
    tn_runtime_args a = { NULL, sets, set2 ? 2 : set1 ? 1 : 0, paths, 2 };
    tn_runtime *rt = NULL;
    ck_assert_msg(tn_runtime_open(ctx, &a, &rt) == 0, "%s", tn_errmsg(ctx));
    return rt;
}

/* A simulator after one short run of the paper's figure 2 design (so that the model is set
 * up for l = 0.4 m, c = 0.4). */
static tn_sim *ready_sim(tn_context *ctx, tn_runtime *rt) {
    tn_sim *sim = NULL;
    ck_assert_msg(tn_sim_new(rt, ctx, &sim) == 0, "%s", tn_errmsg(ctx));
    double x[4] = { 0.4, 0.4, 0.5, 60 };
    tn_sim_result res;
    ck_assert_msg(tn_sim_run(sim, x, &res) == 0, "%s", res.message);
    return sim;
}

START_TEST(tentacle_straight_and_bent) {
    tn_context *ctx = tn_context_new(1);
    tn_runtime *rt = open_rt(ctx, "model.t_end=0.05", NULL);
    tn_sim *sim = ready_sim(ctx, rt);
    /* l = 0.4 m in segments of 0.025 m: 16 segments, 17 points; state 2 n + 3 */
    ck_assert_int_eq(tn_sim_shape(sim, 0, NULL, 0, NULL, NULL), 17);
    double y[35] = { 0 }, xy[2 * 17];
    int mat[17];
    ck_assert_int_eq(tn_sim_shape(sim, 0, y, 17, xy, mat), 17);
    for (int i = 0; i < 17; i++) {
        tt_assert_close(xy[2 * i], -0.025 * i, 1e-15);
        tt_assert_close(xy[2 * i + 1], 0.0, 0.0);
    }
    tt_assert_close(xy[32], -0.4, 1e-12); /* a straight tentacle of length l along -x */
    /* c l = 0.16 m: the segments whose middle is below it (0..5) are stiff */
    for (int i = 0; i < 17; i++) ck_assert_int_eq(mat[i], i <= 6 ? 0 : 1);
    const char *const *names = tn_sim_shape_materials(sim);
    ck_assert_str_eq(names[0], "stiff");
    ck_assert_str_eq(names[1], "soft");
    ck_assert_ptr_null(names[2]);
    /* joint 6 bent by 90 degrees: 6 segments along -x, then 10 along +y */
    for (int i = 6; i < 16; i++) y[2 * i] = PI / 2;
    ck_assert_int_eq(tn_sim_shape(sim, 0, y, 17, xy, mat), 17);
    tt_assert_close(xy[2 * 6], -0.15, 1e-15);
    tt_assert_close(xy[2 * 6 + 1], 0.0, 0.0);
    tt_assert_close(xy[32], -0.15, 1e-12);
    tt_assert_close(xy[33], 0.25, 1e-12);
    /* fewer points asked for: only those written, the count unchanged */
    double few[4] = { 9, 9, 9, 9 };
    ck_assert_int_eq(tn_sim_shape(sim, 0, y, 1, few, NULL), 17);
    tt_assert_close(few[0], 0.0, 0.0);
    tt_assert_close(few[2], 9.0, 0.0);
    tn_sim_free(sim);
    tn_runtime_free(rt);
    tn_context_free(ctx);
}
END_TEST

START_TEST(legacy_straight_and_bent) {
    tn_context *ctx = tn_context_new(1);
    tn_runtime *rt = open_rt(ctx, "model.plugin=tentacle-legacy", "model.t_end=0.05");
    tn_sim *sim = ready_sim(ctx, rt);
    int np = tn_sim_shape(sim, 0, NULL, 0, NULL, NULL), n = np - 1;
    ck_assert_int_ge(n, 2);
    double *y = calloc((size_t)(2 * n), sizeof *y), *xy = malloc((size_t)(2 * np) * sizeof *xy);
    ck_assert_int_eq(tn_sim_shape(sim, 0, y, np, xy, NULL), np);
    double L = 0.4 / (n + 1); /* the Python code's n segments of l / (n + 1) */
    tt_assert_close(xy[2 * n], -n * L, 1e-12);
    tt_assert_close(xy[2 * n + 1], 0.0, 0.0);
    for (int i = 1; i < n; i++) y[2 * i] = PI / 2; /* joint 1 bent by 90 degrees */
    ck_assert_int_eq(tn_sim_shape(sim, 0, y, np, xy, NULL), np);
    tt_assert_close(xy[2 * n], -L, 1e-12);
    tt_assert_close(xy[2 * n + 1], (n - 1) * L, 1e-12);
    free(y);
    free(xy);
    tn_sim_free(sim);
    tn_runtime_free(rt);
    tn_context_free(ctx);
}
END_TEST

START_TEST(shapeless_model_loads) {
    /* an ABI 1.1 ops table (no shape members) loads, and has no shape */
    tn_context *ctx = tn_context_new(1);
    tn_runtime *rt = open_rt(ctx, "model.plugin=fx-shapeless", NULL);
    tn_sim *sim = ready_sim(ctx, rt);
    double y[2] = { 0, 0 }, xy[4];
    ck_assert_int_eq(tn_sim_shape(sim, 0, y, 2, xy, NULL), TN_ERR_UNSUPPORTED);
    ck_assert_str_eq(tn_errmsg(ctx), "model fx-shapeless has no shape op (ABI 1.2)");
    ck_assert_ptr_null(tn_sim_shape_materials(sim));
    tn_sim_free(sim);
    tn_runtime_free(rt);
    tn_context_free(ctx);
}
END_TEST

static long file_size(const char *path) {
    struct stat st;
    return stat(path, &st) == 0 ? (long)st.st_size : -1;
}

static int entries(const char *dir) {
    DIR *d = opendir(dir);
    if (!d) return -1;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) n += e->d_name[0] != '.';
    closedir(d);
    return n;
}

/* Walks a GIF's blocks: the number of images, whether the NETSCAPE2.0 loop extension is there
 * with a count of 0 (forever), and the first frame's delay [1/100 s]. 0, or -1 if malformed. */
static int gif_walk(const char *path, int *w, int *h, int *images, int *loops, int *delay) {
    FILE *f = fopen(path, "rb");
    if (!f) return -1;
    unsigned char hd[13];
    int rc = -1;
    *images = *loops = 0;
    *delay = -1;
    if (fread(hd, 1, 13, f) != 13 || memcmp(hd, "GIF89a", 6) != 0) goto done;
    *w = hd[6] | hd[7] << 8;
    *h = hd[8] | hd[9] << 8;
    if (hd[10] & 0x80) fseek(f, 3L << ((hd[10] & 7) + 1), SEEK_CUR);
    for (;;) {
        int c = fgetc(f);
        if (c == 0x3B) break;
        if (c == 0x21) {
            int label = fgetc(f), first = 1;
            for (;;) {
                int len = fgetc(f);
                if (len <= 0) break;
                unsigned char b[256];
                if (fread(b, 1, (size_t)len, f) != (size_t)len) goto done;
                if (label == 0xFF && first && len == 11 && memcmp(b, "NETSCAPE2.0", 11) == 0) *loops = 1;
                if (label == 0xFF && !first && *loops == 1 && len == 3 && b[0] == 1 && b[1] == 0 && b[2] == 0)
                    *loops = 2;
                if (label == 0xF9 && len == 4 && *delay < 0) *delay = b[1] | b[2] << 8;
                first = 0;
            }
        } else if (c == 0x2C) {
            unsigned char d[9];
            if (fread(d, 1, 9, f) != 9) goto done;
            if (d[8] & 0x80) fseek(f, 3L << ((d[8] & 7) + 1), SEEK_CUR);
            fgetc(f); /* LZW minimum code size */
            for (;;) {
                int len = fgetc(f);
                if (len < 0) goto done;
                if (len == 0) break;
                fseek(f, len, SEEK_CUR);
            }
            (*images)++;
        } else {
            goto done;
        }
    }
    rc = 0;
done:
    fclose(f);
    return rc;
}

START_TEST(plot_and_animate) {
    const char *dir = tt_tmpdir("simplot");
    char cmd[2048], path[1024];
    snprintf(cmd, sizeof cmd, BIN " simulate l=0.4 c=0.4 f=0.5 A=60 --plot %s/figs --animate %s/figs/motion.gif",
             dir, dir);
    char *out = NULL, *err = NULL;
    int st = tt_run(cmd, &out, &err);
    ck_assert_msg(st == 0, "exit %d: %s", st, err);
    static const char *const files[] = { "fig1.png", "fig1.svg", "fig2.png", "fig2.svg",
                                         "shapes.png", "shapes.svg" };
    for (int i = 0; i < 6; i++) {
        snprintf(path, sizeof path, "%s/figs/%s", dir, files[i]);
        ck_assert_msg(file_size(path) > 1000, "%s: %ld bytes", path, file_size(path));
        ck_assert_msg(strstr(out, path) != NULL, "'wrote %s' missing from: %s", path, out);
    }
    ck_assert_int_eq(entries(dir), 1);
    snprintf(path, sizeof path, "%s/figs", dir);
    ck_assert_int_eq(entries(path), 7); /* the six figures and the GIF, no temporary left */
    /* the printed numbers are a plain simulate's */
    ck_assert_msg(strstr(out, "thrust_mN             124.305 mN") != NULL, "%s", out);
    snprintf(path, sizeof path, "%s/figs/motion.gif", dir);
    long size = file_size(path);
    ck_assert_msg(size > 0 && size < 2L * 1024 * 1024, "%s: %ld bytes", path, size);
    int w, h, images, loops, delay;
    ck_assert_int_eq(gif_walk(path, &w, &h, &images, &loops, &delay), 0);
    ck_assert_int_eq(w, 480);
    ck_assert_int_eq(h, 400);
    ck_assert_int_eq(images, 48);
    ck_assert_int_eq(loops, 2);
    ck_assert_int_eq(delay, 4); /* 24 frames per second: 100 / 24 rounded */
    free(out);
    free(err);
    /* the options: 30 frames of 200 x 160 at 10 per second over [10, 12] s */
    snprintf(cmd, sizeof cmd, BIN " simulate --set model.t_end=12 l=0.4 c=0.4 f=0.5 A=60 --animate %s/m2.gif "
             "--frames 30 --fps 10 --size 200x160 --span 10:12", dir);
    st = tt_run(cmd, &out, &err);
    ck_assert_msg(st == 0, "exit %d: %s", st, err);
    snprintf(path, sizeof path, "%s/m2.gif", dir);
    ck_assert_int_eq(gif_walk(path, &w, &h, &images, &loops, &delay), 0);
    ck_assert_int_eq(w, 200);
    ck_assert_int_eq(h, 160);
    ck_assert_int_eq(images, 30);
    ck_assert_int_eq(delay, 10);
    free(out);
    free(err);
}
END_TEST

START_TEST(shapeless_figures) {
    const char *dir = tt_tmpdir("simplot_shapeless");
    char cmd[2048], path[1024];
    snprintf(cmd, sizeof cmd, BIN " simulate" FAULTS " --set model.plugin=fx-shapeless l=0.4 c=0.4 f=0.5 A=60 "
             "--plot %s/figs", dir);
    char *out = NULL, *err = NULL;
    int st = tt_run(cmd, &out, &err);
    ck_assert_msg(st == 0, "exit %d: %s", st, err);
    ck_assert_msg(strstr(out, "no shapes: model fx-shapeless has no shape op (ABI 1.2)\n") != NULL, "%s", out);
    snprintf(path, sizeof path, "%s/figs", dir);
    ck_assert_int_eq(entries(path), 4);
    snprintf(path, sizeof path, "%s/figs/fig2.png", dir);
    ck_assert_int_gt(file_size(path), 1000);
    snprintf(path, sizeof path, "%s/figs/shapes.png", dir);
    ck_assert_int_eq(file_size(path), -1);
    free(out);
    free(err);
    /* nothing to animate: refused before anything is written */
    snprintf(cmd, sizeof cmd, BIN " simulate" FAULTS " --set model.plugin=fx-shapeless l=0.4 c=0.4 f=0.5 A=60 "
             "--plot %s/none --animate %s/none/m.gif", dir, dir);
    st = tt_run(cmd, &out, &err);
    ck_assert_int_eq(st, 2);
    ck_assert_str_eq(err, "tentacle: animation: model fx-shapeless has no shape op (ABI 1.2), nothing to animate\n");
    ck_assert_int_eq(entries(dir), 1);
    free(out);
    free(err);
}
END_TEST

START_TEST(bad_input_writes_nothing) {
    const char *dir = tt_tmpdir("simplot_bad");
    char cmd[4096], file[1024], expect[4096];
    snprintf(file, sizeof file, "%s/afile", dir);
    ck_assert_int_eq(tt_write_file(file, "keep me\n"), 0);
    char *out = NULL, *err = NULL;
    /* a folder that cannot be made: its parent is a file */
    snprintf(cmd, sizeof cmd, BIN " simulate --set model.t_end=2 l=0.4 c=0.4 f=0.5 A=60 --plot %s/sub", file);
    int st = tt_run(cmd, &out, &err);
    ck_assert_int_eq(st, 2);
    snprintf(expect, sizeof expect, "tentacle: the plot folder '%s/sub' cannot be created (its parent '%s' "
             "is not a writable folder)\n", file, file);
    ck_assert_str_eq(err, expect);
    free(out);
    free(err);
    /* a file given as the folder */
    snprintf(cmd, sizeof cmd, BIN " simulate --set model.t_end=2 l=0.4 c=0.4 f=0.5 A=60 --plot %s", file);
    st = tt_run(cmd, &out, &err);
    ck_assert_int_eq(st, 2);
    snprintf(expect, sizeof expect, "tentacle: the plot folder '%s' is not a folder\n", file);
    ck_assert_str_eq(err, expect);
    free(out);
    free(err);
    /* a frame count of 0 */
    snprintf(cmd, sizeof cmd, BIN " simulate --set model.t_end=2 l=0.4 c=0.4 f=0.5 A=60 --plot %s/f "
             "--animate %s/f/m.gif --frames 0", dir, dir);
    st = tt_run(cmd, &out, &err);
    ck_assert_int_eq(st, 2);
    ck_assert_str_eq(err, "tentacle: simulate: --frames '0' is not a whole number from 1 to 10000\n");
    free(out);
    free(err);
    /* a span outside the run [0, 2] s */
    snprintf(cmd, sizeof cmd, BIN " simulate --set model.t_end=2 l=0.4 c=0.4 f=0.5 A=60 --plot %s/f "
             "--animate %s/f/m.gif --span 1:3", dir, dir);
    st = tt_run(cmd, &out, &err);
    ck_assert_int_eq(st, 2);
    ck_assert_str_eq(err, "tentacle: animation: the span [1, 3] s is outside the run [0, 2] s\n");
    free(out);
    free(err);
    /* animation flags without --animate */
    snprintf(cmd, sizeof cmd, BIN " simulate --set model.t_end=2 l=0.4 c=0.4 f=0.5 A=60 --plot %s/f --fps 5", dir);
    st = tt_run(cmd, &out, &err);
    ck_assert_int_eq(st, 2);
    ck_assert_msg(strncmp(err, "tentacle: simulate: --frames, --fps, --size and --span set the animation: "
                          "give --animate FILE.gif\n", 97) == 0, "%s", err);
    free(out);
    free(err);
    /* nothing was written: the folder holds the file alone, unchanged */
    ck_assert_int_eq(entries(dir), 1);
    char *text = tt_read_file(file);
    ck_assert_str_eq(text, "keep me\n");
    free(text);
}
END_TEST

static Suite *suite(void) {
    Suite *s = suite_create("simplot");
    TCase *tc = tcase_create("simplot");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, tentacle_straight_and_bent);
    tcase_add_test(tc, legacy_straight_and_bent);
    tcase_add_test(tc, shapeless_model_loads);
    tcase_add_test(tc, plot_and_animate);
    tcase_add_test(tc, shapeless_figures);
    tcase_add_test(tc, bad_input_writes_nothing);
    suite_add_tcase(s, tc);
    return s;
}

TT_MAIN(suite)
