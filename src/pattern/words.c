/* words.c: the words of Radiance's text files that hold numbers (data
 * files, fonts): white space and # comments between them, the line each is
 * on for messages. */
#include <stdbool.h>

#include "pattern_internal.h"

static bool is_space(int c)
{
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}

icg_status icg_next_word(icg_word_reader *r, char word[ICG_WORD_MAX], bool *at_end, const char *what, icg_error *err)
{
    int c;
    for (;;) { /* white space and # comments */
        c = getc(r->fp);
        if (c == '#')
            while ((c = getc(r->fp)) != EOF && c != '\n')
                ;
        if (c == '\n')
            r->line++;
        else if (!is_space(c))
            break;
    }
    *at_end = c == EOF;
    if (c == EOF)
        return ICG_OK;
    size_t n = 0;
    while (c != EOF && !is_space(c) && !(r->hash_ends_word && c == '#')) {
        if (n + 1 >= ICG_WORD_MAX)
            return icg_error_set(err, ICG_ERR_INPUT, "%s:%d: expected %s, got a word of more than %d characters",
                                 r->path, r->line, what, ICG_WORD_MAX - 1);
        word[n++] = (char)c;
        c = getc(r->fp);
    }
    if (c != EOF)
        ungetc(c, r->fp);
    word[n] = '\0';
    return ICG_OK;
}
