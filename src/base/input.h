/* input: opening the files icgrid reads, refusing what is not a regular
 * file before a byte is read, and telling text from binary data. */
#ifndef ICG_INPUT_H
#define ICG_INPUT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "error.h"

/* Opens path to read (fopen's mode, "r" or "rb") and refuses what is not a
 * regular file: a folder ("PATH: is a folder, not a WHAT"), a device, FIFO
 * or socket ("PATH: not a regular file (a WHAT must be one)"), which could
 * never end (/dev/zero) or block forever (a FIFO with no writer). `what`
 * names what was expected, without its article ("scene file", "image").
 * A file that cannot be opened: "PATH: cannot open WHAT: reason". All are
 * ICG_ERR_INPUT but a failure of the system's own (not a missing or
 * forbidden file), ICG_ERR_IO. *size, when given, is the file's size. */
icg_status icg_input_open(const char *path, const char *mode, const char *what, FILE **fp, uint64_t *size,
                          icg_error *err);

/* The same check by name (stat), for a file named now and read later (a
 * cache file read after the scene is loaded), so the mistake costs no
 * scene load. A missing file passes: its reader reports it, or creates it. */
icg_status icg_input_check(const char *path, const char *what, icg_error *err);

/* Whether these bytes (the start of a file) look like binary data rather
 * than text: a NUL byte, more than 1 in 100 control bytes other than white
 * space, or more than 1 in 10 bytes outside valid UTF-8 (beyond the first
 * four of either, which a text file may hold by accident). */
bool icg_input_is_binary(const unsigned char *bytes, size_t n);

#endif
