/* Products of declared units, simplified to an SI unit with a prefix where they are one
 * (mN*cm/s times 100 is mW). Only the SI symbols below are understood; anything else leaves
 * the product as written. */
#include <math.h>
#include <string.h>

#include "si_units.h"

/* Exponents of kg, m, s, rad and a factor to SI, for each symbol understood. */
typedef struct si_base {
    const char *sym;
    double factor;
    int kg, m, s;
} si_base;

static const si_base bases[] = {
    { "g", 1e-3, 1, 0, 0 },  { "m", 1, 0, 1, 0 },  { "s", 1, 0, 0, 1 },  { "N", 1, 1, 1, -2 },
    { "J", 1, 1, 2, -2 },    { "W", 1, 1, 2, -3 }, { "Pa", 1, 1, -1, -2 }, { "Hz", 1, 0, 0, -1 },
    { "min", 60, 0, 0, 1 },  { "h", 3600, 0, 0, 1 }, { NULL, 0, 0, 0, 0 } };

typedef struct si_prefix {
    char sym;
    int exp10;
} si_prefix;

static const si_prefix prefixes[] = { { 'p', -12 }, { 'n', -9 }, { 'u', -6 }, { 'm', -3 }, { 'c', -2 },
                                      { 'd', -1 },  { 'k', 3 },  { 'M', 6 },  { 'G', 9 },  { 0, 0 } };

/* One symbol such as "cm" or "kW" (len characters at s); 0 if it is not understood. */
static int parse_symbol(const char *s, size_t len, tn_si_dim *d, int sign) {
    for (const si_base *b = bases; b->sym; b++) {
        size_t bl = strlen(b->sym);
        int exp10 = 0;
        if (len == bl && strncmp(s, b->sym, len) == 0) exp10 = 0;
        else if (len == bl + 1 && strncmp(s + 1, b->sym, bl) == 0) {
            const si_prefix *p = prefixes;
            while (p->sym && p->sym != s[0]) p++;
            if (!p->sym) continue;
            exp10 = p->exp10;
        } else
            continue;
        d->log10 += sign * (exp10 + log10(b->factor));
        d->kg += sign * b->kg;
        d->m += sign * b->m;
        d->s += sign * b->s;
        return 1;
    }
    return 0;
}

int tn_si_parse(const char *unit, tn_si_dim *d) {
    if (!unit || !*unit || strcmp(unit, "-") == 0 || strcmp(unit, "1") == 0) return 1;
    int sign = 1;
    const char *p = unit;
    while (*p) {
        size_t len = strcspn(p, "*/");
        if (len == 0 || !parse_symbol(p, len, d, sign)) return 0;
        p += len;
        if (*p == '/') sign = -1; /* everything after a '/' divides: "m/s", "J/kg/s" */
        if (*p) p++;
    }
    return 1;
}

int tn_si_name(const tn_si_dim *d, char *buf, size_t n) {
    static const struct { const char *sym; int kg, m, s; } named[] = {
        { "W", 1, 2, -3 }, { "J", 1, 2, -2 }, { "N", 1, 1, -2 }, { "m", 0, 1, 0 }, { "s", 0, 0, 1 },
        { NULL, 0, 0, 0 } };
    double e = d->log10;
    double r = floor(e + 0.5);
    if (fabs(e - r) > 1e-9) return 0;
    int exp10 = (int)r;
    for (int i = 0; named[i].sym; i++) {
        if (d->kg != named[i].kg || d->m != named[i].m || d->s != named[i].s) continue;
        if (exp10 == 0) {
            snprintf(buf, n, "%s", named[i].sym);
            return 1;
        }
        for (const si_prefix *p = prefixes; p->sym; p++)
            if (p->exp10 == exp10 && (exp10 % 3 == 0 || named[i].m == 1)) {
                snprintf(buf, n, "%c%s", p->sym, named[i].sym);
                return 1;
            }
    }
    return 0;
}
