/* Animated GIFs with giflib (simplot.h): a global palette, the NETSCAPE2.0 loop extension and
 * one graphics control block (the delay) per frame. */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <fcntl.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include <tentacle/host/simplot.h>

#ifndef TN_HAVE_GIFLIB

int tn_gif_write(tn_context *ctx, const char *path, int w, int h, int n,
                 const unsigned char *const *frames, const unsigned char *palette, int ncolours,
                 int delay_cs) {
    (void)path; (void)w; (void)h; (void)n; (void)frames; (void)palette; (void)ncolours;
    (void)delay_cs;
    return tn_error(ctx, TN_ERR_UNSUPPORTED, "this libtentacle was built without giflib "
                    "(install libgif-dev and rebuild)");
}

#else

#include <gif_lib.h>

static int gif_fail(tn_context *ctx, GifFileType *g, const char *tmp, const char *path, int err) {
    if (g) {
        int e2;
        EGifCloseFile(g, &e2);
    }
    unlink(tmp);
    return tn_error(ctx, TN_ERR, "cannot write the animation '%s': %s", path, GifErrorString(err));
}

int tn_gif_write(tn_context *ctx, const char *path, int w, int h, int n,
                 const unsigned char *const *frames, const unsigned char *palette, int ncolours,
                 int delay_cs) {
    if (w < 1 || h < 1 || w > 65535 || h > 65535 || n < 1 || ncolours < 1 || ncolours > 256)
        return tn_error(ctx, TN_ERR_INVALID, "animation '%s': %d frames of %d x %d, %d colours",
                        path, n, w, h, ncolours);
    char tmp[4400];
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
    int err = 0;
    /* opened here so that the file gets the umask's mode (giflib's own open makes it 0600) */
    int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC, 0666);
    if (fd < 0) return tn_error(ctx, TN_ERR, "cannot write '%s': %s", tmp, strerror(errno));
    GifFileType *g = EGifOpenFileHandle(fd, &err);
    if (!g) {
        close(fd);
        unlink(tmp);
        return tn_error(ctx, TN_ERR, "cannot write '%s': %s", tmp, GifErrorString(err));
    }
    int size = 2, bits = 1;
    while (size < ncolours) size <<= 1, bits++;
    GifColorType cols[256];
    memset(cols, 0, sizeof cols);
    for (int i = 0; i < ncolours; i++) {
        cols[i].Red = palette[3 * i];
        cols[i].Green = palette[3 * i + 1];
        cols[i].Blue = palette[3 * i + 2];
    }
    ColorMapObject *map = GifMakeMapObject(size, cols);
    if (!map) return gif_fail(ctx, g, tmp, path, E_GIF_ERR_NOT_ENOUGH_MEM);
    EGifSetGifVersion(g, true);
    int rc = EGifPutScreenDesc(g, w, h, bits, 0, map);
    GifFreeMapObject(map);
    if (rc == GIF_ERROR) return gif_fail(ctx, g, tmp, path, g->Error);
    /* loop forever: NETSCAPE2.0, sub-block 1, count 0 */
    static const GifByteType app[11] = { 'N', 'E', 'T', 'S', 'C', 'A', 'P', 'E', '2', '.', '0' };
    static const GifByteType loop[3] = { 1, 0, 0 };
    if (EGifPutExtensionLeader(g, APPLICATION_EXT_FUNC_CODE) == GIF_ERROR ||
        EGifPutExtensionBlock(g, sizeof app, app) == GIF_ERROR ||
        EGifPutExtensionBlock(g, sizeof loop, loop) == GIF_ERROR ||
        EGifPutExtensionTrailer(g) == GIF_ERROR)
        return gif_fail(ctx, g, tmp, path, g->Error);
    for (int f = 0; f < n; f++) {
        GraphicsControlBlock gcb = { .DisposalMode = DISPOSE_DO_NOT, .UserInputFlag = false,
                                     .DelayTime = delay_cs, .TransparentColor = NO_TRANSPARENT_COLOR };
        GifByteType ext[4];
        EGifGCBToExtension(&gcb, ext);
        if (EGifPutExtension(g, GRAPHICS_EXT_FUNC_CODE, 4, ext) == GIF_ERROR ||
            EGifPutImageDesc(g, 0, 0, w, h, false, NULL) == GIF_ERROR)
            return gif_fail(ctx, g, tmp, path, g->Error);
        for (int y = 0; y < h; y++)
            if (EGifPutLine(g, (GifPixelType *)(frames[f] + (size_t)y * (size_t)w), w) == GIF_ERROR)
                return gif_fail(ctx, g, tmp, path, g->Error);
    }
    if (EGifCloseFile(g, &err) == GIF_ERROR) {
        unlink(tmp);
        return tn_error(ctx, TN_ERR, "cannot write the animation '%s': %s", path, GifErrorString(err));
    }
    if (rename(tmp, path) != 0) {
        int e = errno;
        unlink(tmp);
        return tn_error(ctx, TN_ERR, "cannot write '%s': %s", path, strerror(e));
    }
    return 0;
}

#endif
