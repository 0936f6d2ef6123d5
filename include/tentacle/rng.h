/* tentacle: random-number streams. A tn_rng is an opaque stream of tentacle's own (GSL's
 * mt19937 inside, so the values are those of the 1.x gsl_rng streams bit for bit); plugins
 * draw from the streams the core passes them and need no GSL headers. A stream is used by one
 * thread at a time. */
#ifndef TENTACLE_RNG_H
#define TENTACLE_RNG_H

#include <stddef.h>
#include <stdint.h>

#include "tentacle/export.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct tn_context tn_context;
typedef struct tn_rng tn_rng;

/** A new stream named stream with an index: its seed is derived from the context's seed, the
 * name and the index, so that streams are independent and the same for the same seed whatever
 * the threads or ranks. NULL on no memory. Free it with tn_rng_free. */
TN_API tn_rng *tn_rng_new(const tn_context *ctx, const char *stream, uint64_t index);

/** A new stream seeded with seed as it is (0 counts as the generator's default seed). */
TN_API tn_rng *tn_rng_new_seeded(unsigned long seed);

/** Frees a stream. NULL is allowed. */
TN_API void tn_rng_free(tn_rng *rng);

/** A uniform double in [0, 1) (gsl_rng_uniform). */
TN_API double tn_rng_uniform(tn_rng *rng);

/** A uniform integer in [0, n - 1], n >= 1 (gsl_rng_uniform_int). */
TN_API unsigned long tn_rng_uniform_int(tn_rng *rng, unsigned long n);

/** A normal deviate with mean 0 and standard deviation sigma (gsl_ran_gaussian). */
TN_API double tn_rng_gaussian(tn_rng *rng, double sigma);

/** The generator's next raw 32-bit value, as an unsigned long (gsl_rng_get). */
TN_API unsigned long tn_rng_get(tn_rng *rng);

/** Shuffles n elements of size bytes each at base in place (gsl_ran_shuffle). */
TN_API void tn_rng_shuffle(tn_rng *rng, void *base, size_t n, size_t size);

#ifdef __cplusplus
}
#endif
#endif
