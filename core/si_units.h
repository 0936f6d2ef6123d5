/* Products of declared units as SI units with prefixes (internal to the host). */
#ifndef TENTACLE_SI_UNITS_H
#define TENTACLE_SI_UNITS_H

#include <stddef.h>
#include <stdio.h>

/** A unit's dimension in kg, m and s, and its size as a power of ten of the SI unit. */
typedef struct tn_si_dim {
    double log10;
    int kg, m, s;
} tn_si_dim;

/** Multiplies d by the unit written in unit ("mN", "cm/s", "-" for none); 1 if every symbol
 * is understood (SI symbols with one prefix, g, min, h), else 0 (d is then unusable). */
int tn_si_parse(const char *unit, tn_si_dim *d);

/** Writes d as one named SI unit with a prefix (mW, kJ, N, cm) into buf; 1 if it is one,
 * 0 (buf untouched) if not. */
int tn_si_name(const tn_si_dim *d, char *buf, size_t n);

#endif
