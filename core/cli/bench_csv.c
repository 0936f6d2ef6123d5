/* The rows of `tentacle bench integrators` as CSV, written whole or not at all. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "bench.h"

static void put_num(FILE *f, json_t *v, const char *fmt) {
    fputc(',', f);
    if (json_is_integer(v)) fprintf(f, "%lld", (long long)json_integer_value(v));
    else if (json_is_number(v)) fprintf(f, fmt, json_number_value(v));
}

static void put_text(FILE *f, const char *s) {
    fputs(",\"", f);
    for (; s && *s; s++) {
        if (*s == '"') fputc('"', f);
        fputc(*s == '\n' ? ' ' : *s, f);
    }
    fputc('"', f);
}

int tn_bench_write_csv(const char *path, json_t *rows, const tn_space *sp, int nout,
                       const char *const *outputs) {
    char tmp[4200];
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
    FILE *f = fopen(tmp, "w");
    if (!f) {
        fprintf(stderr, "tentacle: bench integrators: cannot write '%s': %s\n", tmp, strerror(errno));
        return 1;
    }
    fprintf(f, "integrator,jacobian,rtol,atol");
    for (int k = 0; k < sp->dim; k++) fprintf(f, ",%s", sp->name[k]);
    fprintf(f, ",status");
    for (int o = 0; o < nout; o++) fprintf(f, ",error_%s", outputs[o]);
    for (int o = 0; o < nout; o++) fprintf(f, ",ref_error_%s", outputs[o]);
    fprintf(f, ",steps,rhs_evals,jac_evals,wall_s,wall_min_s,wall_max_s,cpu_s,repeats,message\n");
    size_t i;
    json_t *r;
    json_array_foreach(rows, i, r) {
        json_t *jac = json_object_get(r, "jacobian"), *d = json_object_get(r, "design");
        json_t *err = json_object_get(r, "error"), *ref = json_object_get(r, "reference_error");
        fprintf(f, "%s,%s,%g,%g", json_string_value(json_object_get(r, "integrator")),
                json_is_string(jac) ? json_string_value(jac) : "-",
                json_number_value(json_object_get(r, "rtol")), json_number_value(json_object_get(r, "atol")));
        for (int k = 0; k < sp->dim; k++) put_num(f, json_object_get(d, sp->name[k]), "%.10g");
        fprintf(f, ",%s", json_string_value(json_object_get(r, "status")));
        for (int o = 0; o < nout; o++) put_num(f, json_object_get(err, outputs[o]), "%.6e");
        for (int o = 0; o < nout; o++) put_num(f, json_object_get(ref, outputs[o]), "%.6e");
        static const char *const num[] = { "steps", "rhs_evals", "jac_evals", "wall_s", "wall_min_s",
                                           "wall_max_s", "cpu_s", "repeats" };
        for (int k = 0; k < 8; k++) put_num(f, json_object_get(r, num[k]), "%.6f");
        put_text(f, json_string_value(json_object_get(r, "message")));
        fputc('\n', f);
    }
    int bad = ferror(f);
    if (fclose(f) != 0) bad = 1;
    if (bad || rename(tmp, path) != 0) {
        fprintf(stderr, "tentacle: bench integrators: cannot write '%s': %s\n", path, strerror(errno));
        unlink(tmp);
        return 1;
    }
    return 0;
}
