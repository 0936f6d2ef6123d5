/* Progress on stderr: a bar redrawn in place on a terminal, a line every few seconds elsewhere. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <tentacle/context.h>

#include "progress.h"

struct tn_progress {
    char label[64];
    long total;
    int enabled, tty;
    double t0, last;
};

tn_progress *tn_progress_new(const char *label, long total, int enabled) {
    tn_progress *p = calloc(1, sizeof *p);
    if (!p) return NULL;
    snprintf(p->label, sizeof p->label, "%s", label ? label : "");
    p->total = total;
    p->enabled = enabled;
    p->tty = isatty(STDERR_FILENO);
    p->t0 = p->last = tn_now();
    return p;
}

static void fmt_time(double s, char *buf, size_t n) {
    if (s < 0 || s > 1e7) snprintf(buf, n, "--:--");
    else if (s >= 3600) snprintf(buf, n, "%d:%02d:%02d", (int)s / 3600, ((int)s / 60) % 60, (int)s % 60);
    else snprintf(buf, n, "%02d:%02d", (int)s / 60, (int)s % 60);
}

static void draw(tn_progress *p, long done, long failed, int final) {
    double el = tn_now() - p->t0;
    double rate = el > 0 ? (double)done / el : 0;
    char left[32], spent[32];
    fmt_time(rate > 0 ? (double)(p->total - done) / rate : -1, left, sizeof left);
    fmt_time(el, spent, sizeof spent);
    char fail[48] = "";
    if (failed) snprintf(fail, sizeof fail, ", %ld failed", failed);
    if (p->tty) {
        int w = 30, k = p->total ? (int)(w * done / p->total) : w;
        char bar[64];
        for (int i = 0; i < w; i++) bar[i] = i < k ? '#' : '.';
        bar[w] = 0;
        fprintf(stderr, "\r%s [%s] %ld/%ld  %.1f/s  %s elapsed  %s left%s\033[K%s", p->label, bar, done, p->total,
                rate, spent, final ? "00:00" : left, fail, final ? "\n" : "");
    } else {
        fprintf(stderr, "%s: %ld/%ld done, %.1f/s, %s elapsed, %s left%s\n", p->label, done, p->total, rate, spent,
                final ? "00:00" : left, fail);
    }
    fflush(stderr);
}

void tn_progress_update(tn_progress *p, long done, long failed) {
    if (!p || !p->enabled) return;
    double now = tn_now();
    if (now - p->last < (p->tty ? 0.2 : 5.0)) return;
    p->last = now;
    draw(p, done, failed, 0);
}

void tn_progress_finish(tn_progress *p, long done, long failed) {
    if (!p) return;
    if (p->enabled && (p->tty || tn_now() - p->t0 > 1.0)) draw(p, done, failed, 1);
    free(p);
}
