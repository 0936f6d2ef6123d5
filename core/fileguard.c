/* Guards for reading user-given files (regular, bounded in size) and the output folder's lock. */
#define _POSIX_C_SOURCE 200809L
#define _DEFAULT_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <tentacle/host/fileguard.h>

static const char *kind_of(mode_t m) {
    if (S_ISDIR(m)) return "a folder";
    if (S_ISCHR(m)) return "a character device";
    if (S_ISBLK(m)) return "a block device";
    if (S_ISFIFO(m)) return "a pipe";
    if (S_ISSOCK(m)) return "a socket";
    return "not a regular file";
}

static int check_stat(tn_context *ctx, const char *path, const struct stat *sb, long max) {
    if (!S_ISREG(sb->st_mode))
        return tn_error(ctx, TN_ERR_INVALID, "'%s' is %s, not a regular file", path, kind_of(sb->st_mode));
    if (sb->st_size > max)
        return tn_error(ctx, TN_ERR_INVALID, "'%s' is %lld bytes, more than the limit of %ld bytes", path,
                        (long long)sb->st_size, max);
    return 0;
}

int tn_file_check(tn_context *ctx, const char *path, long max) {
    struct stat sb;
    if (stat(path, &sb) != 0) return tn_error(ctx, TN_ERR_IO, "cannot read '%s': %s", path, strerror(errno));
    return check_stat(ctx, path, &sb, max);
}

char *tn_file_read(tn_context *ctx, const char *path, long max, size_t *len, int *rc) {
    *len = 0;
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        int e = errno;
        *rc = tn_error(ctx, TN_ERR_IO, "cannot read '%s': %s", path, strerror(e));
        errno = e;
        return NULL;
    }
    struct stat sb;
    if (fstat(fd, &sb) != 0) *rc = tn_error(ctx, TN_ERR_IO, "cannot read '%s': %s", path, strerror(errno));
    else *rc = check_stat(ctx, path, &sb, max);
    char *buf = *rc ? NULL : malloc((size_t)sb.st_size + 1);
    if (!*rc && !buf) *rc = tn_error(ctx, TN_ERR_NOMEM, "out of memory reading '%s'", path);
    size_t n = 0;
    while (buf && n < (size_t)sb.st_size) {
        ssize_t got = read(fd, buf + n, (size_t)sb.st_size - n);
        if (got < 0 && errno == EINTR) continue;
        if (got < 0) {
            *rc = tn_error(ctx, TN_ERR_IO, "cannot read '%s': %s", path, strerror(errno));
            free(buf);
            buf = NULL;
        }
        if (got <= 0) break;
        n += (size_t)got;
    }
    close(fd);
    if (buf) {
        buf[n] = 0;
        *len = n;
        errno = 0;
    }
    return buf;
}

int tn_dir_lock(tn_context *ctx, const char *dir) {
    char path[4200];
    snprintf(path, sizeof path, "%s/.lock", dir);
    int fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) {
        tn_error(ctx, TN_ERR_STORE, "cannot lock the output folder '%s' (%s): %s", dir, path, strerror(errno));
        return -1;
    }
    if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
        int e = errno;
        char pid[32] = "";
        ssize_t got = pread(fd, pid, sizeof pid - 1, 0);
        pid[got > 0 ? got : 0] = 0;
        pid[strcspn(pid, "\n")] = 0;
        close(fd);
        if (e == EWOULDBLOCK)
            tn_error(ctx, TN_ERR_STORE, "output folder '%s' is in use by process %s (it holds %s); wait for it to end or choose another output folder (-o DIR)",
                     dir, pid[0] ? pid : "(unknown)", path);
        else tn_error(ctx, TN_ERR_STORE, "cannot lock the output folder '%s' (%s): %s", dir, path, strerror(e));
        return -1;
    }
    char pid[32];
    int l = snprintf(pid, sizeof pid, "%d\n", (int)getpid());
    if (ftruncate(fd, 0) != 0 || pwrite(fd, pid, (size_t)l, 0) != l) {
        /* the lock holds without the PID in it */
    }
    return fd;
}
