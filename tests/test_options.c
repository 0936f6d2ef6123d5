/* The option engine: defaults, parsing, ranges, choices, lists, unknown keys, formatting,
 * numbers out of a double's range, long values cut in messages, shortest round-trip digits. */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include <tentacle/options.h>

#include "testutil.h"

typedef struct st {
    int flag, count, choice;
    double rate;
    char name[TN_STR_MAX];
    tn_dlist widths;
} st;

static const char *const acts[] = { "tanh", "relu", "silu", NULL };
static const tn_option table[] = {
    TN_OPT_BOOL_(st, flag, "flag", "true", "a switch"),
    TN_OPT_INT_(st, count, "count", "8", 2, 100, "a count"),
    TN_OPT_DOUBLE_(st, rate, "learning_rate", "1e-3", 0, 1, NULL, "a rate"),
    TN_OPT_STRING_(st, name, "name", "out", "a name"),
    TN_OPT_ENUM_(st, choice, "activation", "relu", acts, "a choice"),
    TN_OPT_DLIST_(st, widths, "hidden", "64 64", 1, 4096, 1, 4, NULL, "widths"),
    TN_OPT_END
};

static tn_context *ctx;
static st s;

static void setup(void) {
    ctx = tn_context_new(1);
    memset(&s, 0, sizeof s);
    ck_assert_int_eq(tn_options_defaults(ctx, table, &s), 0);
}
static void teardown(void) { tn_context_free(ctx); }

START_TEST(defaults) {
    ck_assert_int_eq(s.flag, 1);
    ck_assert_int_eq(s.count, 8);
    ck_assert(s.rate == 1e-3);
    ck_assert_str_eq(s.name, "out");
    ck_assert_int_eq(s.choice, 1);
    ck_assert_int_eq(s.widths.n, 2);
    ck_assert(s.widths.v[0] == 64 && s.widths.v[1] == 64);
}
END_TEST

START_TEST(parses_each_type) {
    ck_assert_int_eq(tn_option_set(ctx, table, &s, "flag", "off"), 0);
    ck_assert_int_eq(s.flag, 0);
    ck_assert_int_eq(tn_option_set(ctx, table, &s, "count", "100"), 0);
    ck_assert_int_eq(s.count, 100);
    ck_assert_int_eq(tn_option_set(ctx, table, &s, "learning_rate", "0.25"), 0);
    ck_assert(s.rate == 0.25);
    ck_assert_int_eq(tn_option_set(ctx, table, &s, "activation", "silu"), 0);
    ck_assert_int_eq(s.choice, 2);
    ck_assert_int_eq(tn_option_set(ctx, table, &s, "hidden", "32, 16 8"), 0);
    ck_assert_int_eq(s.widths.n, 3);
    ck_assert(s.widths.v[2] == 8);
}
END_TEST

static void refused(const char *key, const char *value, const char *msg) {
    st before = s;
    ck_assert_int_eq(tn_option_set(ctx, table, &s, key, value), TN_ERR_INVALID);
    ck_assert_str_eq(tn_errmsg(ctx), msg);
    ck_assert_msg(memcmp(&before, &s, sizeof s) == 0, "a refused value left the state unchanged");
}

START_TEST(refusals) {
    refused("count", "101", "count = 101: expected an integer in [2, 100]");
    refused("count", "7.5", "count = 7.5: expected an integer in [2, 100]");
    refused("learning_rate", "nan", "learning_rate = nan: expected a finite number in [0, 1]");
    refused("learning_rate", "inf", "learning_rate = inf: expected a finite number in [0, 1]");
    refused("learning_rate", "", "learning_rate = : expected a finite number in [0, 1]");
    refused("learning_rate", "1e-3x", "learning_rate = 1e-3x: expected a finite number in [0, 1]");
    refused("flag", "maybe", "flag = maybe: expected a boolean (true or false)");
    refused("activation", "gelu", "activation = gelu: expected one of tanh, relu, silu");
    refused("hidden", "64 64 64 64 64", "hidden = 64 64 64 64 64: expected a list of 1 to 4 numbers, each finite in [1, 4096]");
    refused("hidden", "64 nan", "hidden = 64 nan: expected a list of 1 to 4 numbers, each finite in [1, 4096]");
    refused("hidden", "", "hidden = : expected a list of 1 to 4 numbers, each finite in [1, 4096]");
}
END_TEST

/* Numbers out of a double's range are refused with the reason; a subnormal is accepted. */
START_TEST(double_range) {
    refused("learning_rate", "1e400", "learning_rate = 1e400: the value is too large for a double (above about 1.8e308): expected a finite number in [0, 1]");
    refused("learning_rate", " 1e-400 ", "learning_rate =  1e-400 : the value is too small for a double (below about 4.9e-324, it would read as 0): expected a finite number in [0, 1]");
    refused("hidden", "64 -1e999", "hidden = 64 -1e999: -1e999 is too large for a double (above about 1.8e308): expected a list of 1 to 4 numbers, each finite in [1, 4096]");
    ck_assert_int_eq(tn_option_set(ctx, table, &s, "learning_rate", "1e-310"), 0);
    ck_assert(s.rate == 1e-310 && s.rate > 0);
    char buf[64];
    tn_option_format(&table[2], &s, buf, sizeof buf);
    ck_assert_str_eq(buf, "1e-310");
    double v = 42;
    ck_assert_ptr_null(tn_parse_double("4.9406564584124654e-324", &v));
    ck_assert(v > 0 && v * 0.5 == 0);
    ck_assert_str_eq(tn_parse_double("nan", &v), "not finite");
    ck_assert_str_eq(tn_parse_double("-inf", &v), "not finite");
    ck_assert_str_eq(tn_parse_double("0x", &v), "not a number");
    ck_assert_str_eq(tn_parse_double("  ", &v), "not a number");
    ck_assert_ptr_null(tn_parse_double("0e-400", &v));
    ck_assert(v == 0);
}
END_TEST

/* Numbers are decimal: strtod's hexadecimal floats are refused, with the same reason as in
 * `simulate NAME=VALUE`, which reads them with tn_parse_double too. */
START_TEST(hex_refused) {
    double v = 42;
    ck_assert_str_eq(tn_parse_double("0x1p-1", &v), "not a decimal number");
    ck_assert_str_eq(tn_parse_double(" -0X10 ", &v), "not a decimal number");
    ck_assert(v == 42);
    ck_assert_ptr_null(tn_parse_double("+0.5e1", &v));
    ck_assert(v == 5);
    refused("learning_rate", "0x1p-1", "learning_rate = 0x1p-1: the value is not a decimal number: expected a finite number in [0, 1]");
    refused("hidden", "64 0x10", "hidden = 64 0x10: 0x10 is not a decimal number: expected a list of 1 to 4 numbers, each finite in [1, 4096]");
}
END_TEST

/* Values longer than TN_EXCERPT_CHARS are cut in messages, with their length, never mid-character. */
START_TEST(long_values_cut) {
    char big[5001], want[200], buf[128];
    memset(big, 'a', 5000);
    big[5000] = 0;
    snprintf(want, sizeof want, "name = %.60s... (5000 characters): expected a text of at most %d characters", big, TN_STR_MAX - 1);
    refused("name", big, want);
    ck_assert_str_eq(tn_value_excerpt("short", buf, sizeof buf), "short");
    memset(big, 'a', 60);
    big[60] = 0;
    ck_assert_str_eq(tn_value_excerpt(big, buf, sizeof buf), big); /* 60: whole */
    memcpy(big + 59, "\xc3\xa9z", 4);                               /* an e-acute across byte 60 */
    snprintf(want, sizeof want, "%.59s... (62 characters)", big);
    ck_assert_str_eq(tn_value_excerpt(big, buf, sizeof buf), want);
}
END_TEST

/* The shortest text that reads back: the double below 0.1 is not "0.1". */
START_TEST(shortest_digits) {
    char buf[64];
    tn_format_double(buf, sizeof buf, nextafter(0.1, 0));
    ck_assert_str_eq(buf, "0.09999999999999999");
    tn_format_double(buf, sizeof buf, 0.1 + 0.2);
    ck_assert_str_eq(buf, "0.30000000000000004");
    tn_format_double(buf, sizeof buf, 0.1);
    ck_assert_str_eq(buf, "0.1");
    tn_format_double(buf, sizeof buf, 5e-324);
    ck_assert_str_eq(buf, "5e-324");
    static const tn_option t2[] = { TN_OPT_DOUBLE_(st, rate, "r", "0.5", 0.1, 0.30000000000000004, NULL, "r"), TN_OPT_END };
    tn_option_expected(&t2[0], buf, sizeof buf);
    ck_assert_str_eq(buf, "a finite number in [0.1, 0.30000000000000004]");
}
END_TEST

START_TEST(unknown_key_names_closest) {
    refused("learning_rat", "1", "unknown key 'learning_rat' (did you mean 'learning_rate'?)");
    refused("activaton", "1", "unknown key 'activaton' (did you mean 'activation'?)");
    refused("zzz", "1", "unknown key 'zzz'");
}
END_TEST

START_TEST(format_round_trips) {
    char buf[512];
    const double vals[] = { 0.1, 1.0 / 3.0, 1e-300, 123456789.125, -0.0 };
    for (int i = 0; i < 5; i++) {
        s.rate = vals[i];
        tn_option_format(&table[2], &s, buf, sizeof buf);
        st t = s;
        t.rate = 42;
        ck_assert_int_eq(tn_option_parse(ctx, &table[2], &t, buf), vals[i] < 0 || vals[i] > 1 ? TN_ERR_INVALID : 0);
        if (vals[i] >= 0 && vals[i] <= 1) ck_assert_msg(memcmp(&t.rate, &vals[i], sizeof(double)) == 0, "%s", buf);
    }
    s.rate = 0.1;
    tn_option_format(&table[2], &s, buf, sizeof buf);
    ck_assert_str_eq(buf, "0.1");
    ck_assert_int_eq(tn_option_set(ctx, table, &s, "hidden", "0.5e1 7"), 0);
    tn_option_format(&table[5], &s, buf, sizeof buf);
    ck_assert_str_eq(buf, "5 7");
    tn_option_format(&table[4], &s, buf, sizeof buf);
    ck_assert_str_eq(buf, "relu");
    tn_option_format(&table[0], &s, buf, sizeof buf);
    ck_assert_str_eq(buf, "true");
}
END_TEST

START_TEST(closest) {
    ck_assert_str_eq(tn_option_closest(table, "hiden"), "hidden");
    ck_assert_str_eq(tn_option_closest(table, "COUNT"), "count");
    ck_assert_ptr_null(tn_option_closest(table, "qqqqqqqq"));
}
END_TEST

static Suite *suite(void) {
    Suite *su = suite_create("options");
    TCase *tc = tcase_create("options");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, defaults);
    tcase_add_test(tc, parses_each_type);
    tcase_add_test(tc, refusals);
    tcase_add_test(tc, double_range);
    tcase_add_test(tc, hex_refused);
    tcase_add_test(tc, long_values_cut);
    tcase_add_test(tc, shortest_digits);
    tcase_add_test(tc, unknown_key_names_closest);
    tcase_add_test(tc, format_round_trips);
    tcase_add_test(tc, closest);
    suite_add_tcase(su, tc);
    return su;
}

TT_MAIN(suite)
