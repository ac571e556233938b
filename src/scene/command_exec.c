/* command_exec.c: runs a program of an inline command, when the user allows
 * it (--allow-commands), with fork and exec of its words: no shell ever reads
 * the line, so nothing in a scene file is shell syntax. */
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "scene_internal.h"

/* Reads the child's output until it closes it (or prints too much). */
static icg_status read_all(int fd, const char *name, size_t max_bytes, char **text, size_t *len, icg_error *err)
{
    size_t cap = 1 << 16, n = 0;
    char *buf = malloc(cap);
    if (!buf)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
    for (;;) {
        if (n + 1 >= cap) {
            if (cap > max_bytes) {
                free(buf);
                return icg_error_set(err, ICG_ERR_INPUT, "'%s' printed more than %zu bytes", name, max_bytes);
            }
            char *b = realloc(buf, cap * 2);
            if (!b) {
                free(buf);
                return icg_error_set(err, ICG_ERR_NOMEM, "out of memory reading the output of '%s'", name);
            }
            buf = b;
            cap *= 2;
        }
        ssize_t got = read(fd, buf + n, cap - n - 1);
        if (got < 0 && errno == EINTR)
            continue;
        if (got < 0) {
            free(buf);
            return icg_error_set(err, ICG_ERR_IO, "reading the output of '%s': %s", name, strerror(errno));
        }
        if (got == 0)
            break;
        n += (size_t)got;
    }
    buf[n] = '\0';
    *text = buf;
    *len = n;
    return ICG_OK;
}

icg_status icg_command_capture(char *const *argv, const char *dir, size_t max_bytes, char **text, size_t *len,
                               icg_error *err)
{
    int fds[2], report[2];
    if (pipe(fds) != 0)
        return icg_error_set(err, ICG_ERR_IO, "cannot run '%s': %s", argv[0], strerror(errno));
    /* a second pipe, closed on exec, carries exec's failure back to the parent */
    if (pipe(report) != 0 || fcntl(report[1], F_SETFD, FD_CLOEXEC) != 0) {
        close(fds[0]);
        close(fds[1]);
        return icg_error_set(err, ICG_ERR_IO, "cannot run '%s': %s", argv[0], strerror(errno));
    }
    pid_t pid = fork();
    if (pid < 0) {
        int e = errno;
        close(fds[0]);
        close(fds[1]);
        close(report[0]);
        close(report[1]);
        return icg_error_set(err, ICG_ERR_IO, "cannot run '%s': %s", argv[0], strerror(e));
    }
    if (pid == 0) {
        int e = 0;
        if (dup2(fds[1], STDOUT_FILENO) < 0 || (dir && dir[0] && chdir(dir) != 0))
            e = errno;
        close(fds[0]);
        close(fds[1]);
        close(report[0]);
        int devnull = open("/dev/null", O_RDONLY);
        if (devnull >= 0) { /* it reads no scene from us */
            dup2(devnull, STDIN_FILENO);
            close(devnull);
        }
        if (!e) {
            execvp(argv[0], argv);
            e = errno;
        }
        ssize_t ignored = write(report[1], &e, sizeof e);
        (void)ignored;
        _exit(127);
    }
    close(fds[1]);
    close(report[1]);
    icg_status st = read_all(fds[0], argv[0], max_bytes, text, len, err);
    close(fds[0]);
    int exec_errno = 0;
    ssize_t got;
    do
        got = read(report[0], &exec_errno, sizeof exec_errno);
    while (got < 0 && errno == EINTR);
    close(report[0]);
    if (st)
        kill(pid, SIGKILL); /* it printed too much: stop it before waiting */
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR)
        ;
    if (st)
        return st;
    const char *why = NULL;
    if (got == (ssize_t)sizeof exec_errno)
        why = strerror(exec_errno);
    if (why || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        free(*text);
        *text = NULL;
        if (why)
            return icg_error_set(err, ICG_ERR_INPUT, "cannot run '%s': %s", argv[0], why);
        if (WIFSIGNALED(status))
            return icg_error_set(err, ICG_ERR_INPUT, "'%s' was killed by signal %d", argv[0], WTERMSIG(status));
        return icg_error_set(err, ICG_ERR_INPUT, "'%s' failed with exit status %d", argv[0], WEXITSTATUS(status));
    }
    return ICG_OK;
}
