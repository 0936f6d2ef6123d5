/* The model's declared outputs named in a message (internal to the host). */
#ifndef TENTACLE_OUTPUT_NAMES_H
#define TENTACLE_OUTPUT_NAMES_H

#include <stddef.h>

#include <tentacle/model.h>

/** Writes "a, b, ..." of the nout outputs' names into buf (n bytes; cut short when full). */
void tn_output_names(const tn_output_desc *outs, int nout, char *buf, size_t n);

#endif
