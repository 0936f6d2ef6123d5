/* The model's declared outputs named in a message (output_names.h). */
#include <stdio.h>

#include "output_names.h"

void tn_output_names(const tn_output_desc *outs, int nout, char *buf, size_t n) {
    size_t len = 0;
    buf[0] = 0;
    for (int i = 0; i < nout && len < n; i++)
        len += (size_t)snprintf(buf + len, n - len, "%s%s", i ? ", " : "", outs[i].name);
}
