/* Helpers for the Check suites. */
#ifndef TENTACLE_TESTUTIL_H
#define TENTACLE_TESTUTIL_H

#include <check.h>
#include <math.h>

#include <tentacle/context.h>
#include <tentacle/host/registry.h>
#include <tentacle/host/runtime.h>

/** Runs a shell command; captures stdout and stderr (malloc'd, may be NULL) and returns the
 * exit status (or -1). */
int tt_run(const char *cmd, char **out, char **err);

/** Runs a shell command with its stderr read line by line, and kills it (SIGKILL) at the first
 * line that starts with prefix, on the line itself (no timing); stdout is discarded. Returns 1
 * if it was killed so, 0 if it ended first (or could not be started). */
int tt_run_kill_at(const char *cmd, const char *prefix);

/** The first column of the first row of a query of dir/samples.db (opened read-only), as an
 * integer or a double; asserts that the query gives a row. */
long tt_db_long(const char *dir, const char *sql);
double tt_db_double(const char *dir, const char *sql);

/** A fresh empty folder under the build's tests/tmp, named after tag; returns a static path
 * valid until the next call. */
const char *tt_tmpdir(const char *tag);

/** The hand-built study folder tests/data/study, for the report and plot tests. */
#define TT_STUDY TN_TEST_SOURCE_DIR "/data/study"

/** A copy of TT_STUDY in a fresh temporary folder named after tag; a static path, as tt_tmpdir. */
const char *tt_copy_study(const char *tag);

/** A design space of dim variables (the first nmodel the model's), unit "-", with these names
 * and bounds. */
tn_space tt_space(int dim, int nmodel, const char *const *names, const double *lo, const double *hi);

/** Loads the build tree's plugin file (e.g. "gp.so") into reg and returns its descriptor of
 * this kind and name; asserts both. */
const tn_plugin_desc *tt_plugin(tn_registry *reg, tn_context *ctx, const char *file, tn_kind kind,
                                const char *name);

/** Writes text to a file; returns 0 on success. */
int tt_write_file(const char *path, const char *text);

/** Reads a whole file (malloc'd), or NULL. */
char *tt_read_file(const char *path);

/** Asserts |a - b| <= tol, with both values in the message. */
#define tt_assert_close(a, b, tol) do { double a_ = (a), b_ = (b), t_ = (tol); \
    ck_assert_msg(fabs(a_ - b_) <= t_, "%s = %.17g, expected %.17g within %g", #a, a_, b_, t_); } while (0)

/** Asserts |a - b| <= rel * |b|. */
#define tt_assert_rel(a, b, rel) do { double a_ = (a), b_ = (b), r_ = (rel); \
    ck_assert_msg(fabs(a_ - b_) <= r_ * fabs(b_), "%s = %.17g, expected %.17g within %g relative", #a, a_, b_, r_); } while (0)

/** The prefix of a command run on 2 MPI ranks of this machine, ended after 5 minutes (a hang
 * fails the test with exit status 124 instead of stalling the suite). */
#define TT_MPIRUN "timeout 300 mpirun --allow-run-as-root --oversubscribe -n 2"

/** The main() of a suite file: runs the suite made by fn and returns nonzero on failure. */
#define TT_MAIN(fn) int main(void) { \
    SRunner *sr_ = srunner_create(fn()); srunner_run_all(sr_, CK_NORMAL); \
    int nf_ = srunner_ntests_failed(sr_); srunner_free(sr_); return nf_ ? 1 : 0; }

#endif
