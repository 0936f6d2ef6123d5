/* The hypervolume's unit: the product of the objectives' declared units divided by hv_scale,
 * written as one SI unit with its prefix where it is one, else as the product. */
#include <check.h>
#include <string.h>

#include <tentacle/host/objectives.h>

static const char *hv_unit(double scale, int n, const char *u0, const char *u1, const char *u2) {
    static char buf[128];
    tn_objectives o;
    memset(&o, 0, sizeof o);
    o.n = n;
    o.unit[0] = u0;
    o.unit[1] = u1;
    o.unit[2] = u2;
    tn_objectives_hv_unit(&o, scale, buf, sizeof buf);
    return buf;
}

START_TEST(written_out_when_no_si_unit) {
    ck_assert_str_eq(hv_unit(1, 2, "mN", "cm/s", NULL), "mN*cm/s");     /* 1e-5 W: no prefix */
    ck_assert_str_eq(hv_unit(0.01, 3, "N", "m/s", "-"), "100 N*m/s");   /* 100 W has none either */
    ck_assert_str_eq(hv_unit(1e308, 2, "mN", "cm/s", NULL), "1e-308 mN*cm/s");
    ck_assert_str_eq(hv_unit(1, 2, "furlong", "s", NULL), "furlong*s"); /* not an SI symbol */
    ck_assert_str_eq(hv_unit(1, 2, "-", "-", NULL), "-");
}
END_TEST

START_TEST(named_units_and_prefixes) {
    ck_assert_str_eq(hv_unit(1, 2, "N", "m/s", NULL), "W");
    ck_assert_str_eq(hv_unit(1, 3, "N", "m/s", "-"), "W");        /* a dimensionless efficiency */
    ck_assert_str_eq(hv_unit(1, 2, "kN", "m", NULL), "kJ");
    ck_assert_str_eq(hv_unit(1, 2, "W", "s", NULL), "J");
    ck_assert_str_eq(hv_unit(1e-3, 2, "N", "m/s", NULL), "kW");
    ck_assert_str_eq(hv_unit(1, 1, "cm", NULL, NULL), "cm");
    ck_assert_str_eq(hv_unit(1, 2, "m/s", "s", NULL), "m");
    ck_assert_str_eq(hv_unit(1, 2, "mm/s", "min", NULL), "mm/s*min");   /* 0.06 m: no prefix */
    ck_assert_str_eq(hv_unit(0.01, 2, "mN", "cm/s", NULL), "mW");        /* the paper's model */
}
END_TEST

static Suite *suite(void) {
    Suite *s = suite_create("units");
    TCase *t = tcase_create("hv");
    tcase_add_test(t, written_out_when_no_si_unit);
    tcase_add_test(t, named_units_and_prefixes);
    suite_add_tcase(s, t);
    return s;
}

int main(void) {
    SRunner *r = srunner_create(suite());
    srunner_run_all(r, CK_NORMAL);
    int failed = srunner_ntests_failed(r);
    srunner_free(r);
    return failed ? 1 : 0;
}
