/* pattern_internal: what the readers of src/pattern/ share. Private to it. */
#ifndef ICG_PATTERN_INTERNAL_H
#define ICG_PATTERN_INTERNAL_H

#include <stdbool.h>
#include <stdio.h>

#include "pattern.h"

#define ICG_WORD_MAX 64 /* a word's characters and its NUL */

/* A text file read a word at a time (words.c). */
typedef struct {
    const char *path;
    FILE *fp;
    int line;            /* of the last word read, from 1 */
    bool hash_ends_word; /* fonts: "12#" is 12 and a comment; data files read it as one word */
} icg_word_reader;

/* The next word, after white space and # comments; *at_end (and ICG_OK)
 * when the file ends first. Fails on a word longer than ICG_WORD_MAX - 1,
 * naming `what` was expected. */
icg_status icg_next_word(icg_word_reader *r, char word[ICG_WORD_MAX], bool *at_end, const char *what, icg_error *err);

#endif
