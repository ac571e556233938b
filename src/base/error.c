#include "error.h"

#include <stdio.h>
#include <string.h>

/* Messages quote what the user gave (words of a scene, file names), which
 * may hold any byte: control bytes and bytes that are not UTF-8 become '?',
 * so a message never drives the terminal or prints a binary file's bytes. */
static void make_printable(char *m)
{
    unsigned char *b = (unsigned char *)m;
    for (size_t i = 0; b[i]; i++) {
        if (b[i] < 0x20 || b[i] == 0x7f) {
            b[i] = '?';
        } else if (b[i] >= 0x80) {
            size_t len = b[i] >= 0xf0 && b[i] <= 0xf4 ? 4 : b[i] >= 0xe0 && b[i] < 0xf0 ? 3 : b[i] >= 0xc2 && b[i] < 0xe0 ? 2 : 0;
            size_t k = 1;
            while (len && k < len && (b[i + k] & 0xc0) == 0x80)
                k++;
            if (len && k == len)
                i += len - 1;
            else
                b[i] = '?';
        }
    }
}

icg_status icg_error_vset(icg_error *err, icg_status status, const char *fmt, va_list ap)
{
    if (err) {
        err->status = status;
        vsnprintf(err->message, sizeof err->message, fmt, ap);
        make_printable(err->message);
    }
    return status;
}

icg_status icg_error_set(icg_error *err, icg_status status, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    icg_error_vset(err, status, fmt, ap);
    va_end(ap);
    return status;
}

icg_status icg_error_prefix(icg_error *err, const char *fmt, ...)
{
    if (!err)
        return ICG_OK;
    char prefix[ICG_ERROR_MAX];
    char old[ICG_ERROR_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(prefix, sizeof prefix, fmt, ap);
    va_end(ap);
    memcpy(old, err->message, sizeof old);
    size_t n = strlen(prefix);
    if (n >= sizeof err->message)
        n = sizeof err->message - 1;
    memcpy(err->message, prefix, n);
    snprintf(err->message + n, sizeof err->message - n, "%.*s", (int)(sizeof err->message - n - 1), old);
    make_printable(err->message);
    return err->status;
}

void icg_error_clear(icg_error *err)
{
    if (err) {
        err->status = ICG_OK;
        err->message[0] = '\0';
    }
}

int icg_error_exit_code(icg_status status)
{
    return status == ICG_OK ? 0 : status == ICG_ERR_INPUT ? 2 : 1;
}
