/* The display width of UTF-8 text, and the padding of a table's cells by it: a name of
 * plugin, option, variable or output may hold UTF-8 (plugin.h), whose bytes are not columns.
 * Internal to tentacle (libtentacle, the host and the command), not an installed header. */
#ifndef TENTACLE_CORE_TEXT_WIDTH_H
#define TENTACLE_CORE_TEXT_WIDTH_H

#include <stdio.h>

#include <tentacle/export.h>

/* The columns s takes on a terminal: the sum of wcwidth (in the C library's C.UTF-8 locale,
 * whatever the process's locale) over its UTF-8 characters; a character wcwidth does not know,
 * a byte that is not valid UTF-8, or every character when that locale is missing, counts one
 * column. NULL is 0. */
TN_API int tn_text_width(const char *s);

/* Writes s padded with spaces to width columns, as printf's "%*s" does with bytes: on the
 * right when width < 0 (left-aligned, "%-*s"), on the left when width > 0; s wider than
 * |width| is written whole. NULL is written as "". */
TN_API void tn_text_pad(FILE *f, const char *s, int width);

#endif
