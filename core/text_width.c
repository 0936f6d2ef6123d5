/* The display width of UTF-8 text and the padding of table cells by it. */
#define _POSIX_C_SOURCE 200809L
#define _XOPEN_SOURCE 700
#include <locale.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <wchar.h>

#include "text_width.h"

static locale_t utf8_locale = (locale_t)0;
static pthread_once_t utf8_once = PTHREAD_ONCE_INIT;

static void utf8_open(void) { utf8_locale = newlocale(LC_CTYPE_MASK, "C.UTF-8", (locale_t)0); }

int tn_text_width(const char *s) {
    if (!s) return 0;
    pthread_once(&utf8_once, utf8_open);
    locale_t old = utf8_locale ? uselocale(utf8_locale) : (locale_t)0;
    mbstate_t st;
    memset(&st, 0, sizeof st);
    size_t left = strlen(s);
    int cols = 0;
    while (left > 0) {
        wchar_t wc;
        size_t k = utf8_locale ? mbrtowc(&wc, s, left, &st) : (size_t)-1;
        if (k == (size_t)-1 || k == (size_t)-2 || k == 0) {
            /* no locale, or not UTF-8: one column per character start (not a continuation byte) */
            if (utf8_locale) memset(&st, 0, sizeof st);
            if (((unsigned char)*s & 0xC0) != 0x80 || utf8_locale) cols++;
            s++;
            left--;
            continue;
        }
        int w = wcwidth(wc);
        cols += w >= 0 ? w : 1;
        s += k;
        left -= k;
    }
    if (utf8_locale) uselocale(old);
    return cols;
}

void tn_text_pad(FILE *f, const char *s, int width) {
    if (!s) s = "";
    int want = width < 0 ? -width : width;
    int pad = want - tn_text_width(s);
    if (width > 0)
        for (int i = 0; i < pad; i++) fputc(' ', f);
    fputs(s, f);
    if (width < 0)
        for (int i = 0; i < pad; i++) fputc(' ', f);
}
