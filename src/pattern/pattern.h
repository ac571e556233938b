/* pattern: what Radiance's patterns, textures and mixtures need besides the
 * function language: data files (a grid of values interpolated over up to
 * six coordinates, for brightdata, colordata and light distributions),
 * spectra and hyperspectral pictures (spectrum, specfile, specfunc, specdata,
 * specpict) turned to RGB, and
 * polygon fonts and the text laid out in them (brighttext, colortext,
 * mixtext). */
#ifndef ICG_PATTERN_H
#define ICG_PATTERN_H

#include <stdbool.h>

#include "base/error.h"

#define ICG_DATA_MAX_DIMS 6

/* One coordinate of a data grid: `count` points from origin to
 * origin + size, evenly spaced, or at `points` when the file lists them. */
typedef struct {
    double origin, size;
    int count;
    double *points; /* NULL when evenly spaced */
} icg_data_dim;

typedef struct {
    int dims;
    icg_data_dim dim[ICG_DATA_MAX_DIMS];
    float *values; /* the last coordinate changes fastest */
    long value_count;
} icg_data;

/* Reads a Radiance data file: the number of dimensions, then `begin end
 * count` for each (or `0 0 count` and the count points), then the values.
 * Errors name the file and line. */
icg_status icg_data_load(const char *path, icg_data **data, icg_error *err);
void icg_data_free(icg_data *data);

/* The value at pt (one coordinate per dimension), linear between grid
 * points; past the grid it extrapolates for one division and then falls
 * off as 1/distance, as Radiance's does. */
double icg_data_value(const icg_data *data, const double *pt);

/* For a grid of two or more dimensions: the values along the last
 * dimension (dim[dims-1].count of them, into out) at pt over the others
 * (dims-1 coordinates), interpolated as icg_data_value does: what
 * icg_data_value gives at each grid point of the last dimension. */
void icg_data_vector(const icg_data *data, const double *pt, double *out);

/* ---- Spectra: Radiance 6's spectral patterns in its RGB mode (spectrum.c) ----
 *
 * A spectrum is `n` values of uniform bands from wavelength wl0 to wl1 (nm,
 * either order; values[0] is the band at the wl0 end). Radiance's RGB mode
 * sees 380..780 nm, at most 24 bands at a time. */
#define ICG_SPECTRUM_WL_SHORT 380.0
#define ICG_SPECTRUM_WL_LONG 780.0
#define ICG_SPECTRUM_MAX_BANDS 24

/* Whether wl0..wl1 overlaps 380..780 nm. */
bool icg_spectrum_visible(double wl0, double wl1);

/* Resamples n uniform bands over swl0..swl1 onto m over dwl0..dwl1 (each
 * range in either order, the first value at its first end): each new band
 * is the mean of the old over it, zero where there is none, so the
 * integral over the overlap is kept. */
void icg_spectrum_resample(const double *src, int n, double swl0, double swl1, double *dst, int m, double dwl0,
                           double dwl1);

/* CIE 1931 XYZ of n bands over wl0..wl1, with band edges at whole nm
 * rounded down (as Radiance takes them), scaled so that an equal-energy
 * spectrum of 1 over the whole visible gives 1, 1, 1. */
void icg_spectrum_xyz(const double *bands, int n, double wl0, double wl1, double xyz[3]);

/* XYZ to Radiance's RGB (primaries (0.640, 0.330), (0.290, 0.600), (0.150,
 * 0.060), equal-energy white), a negative channel desaturated toward the
 * grey of the same Y until it is 0 (black for a negative Y). */
void icg_xyz_to_rgb(const double xyz[3], double rgb[3]);

/* The RGB of a spectrum as Radiance 6 makes it in RGB mode: integrated as it
 * is when wl0 > wl1 and n <= 24, else resampled first onto bands over 380..780
 * (n * 400 / |wl1 - wl0| of them, rounded up, 3 to 24); three bands are R, G,
 * B as they are. */
void icg_spectrum_to_rgb(const double *values, int n, double wl0, double wl1, double rgb[3]);

/* Reads a hyperspectral picture (Radiance 6's .hsr: a header with
 * FORMAT=Radiance_spectra, NCOMP=N (4 to 24) and WAVELENGTH_SPLITS= long
 * .. short, the resolution -Y rows +X columns, then per pixel N bytes and
 * a common exponent) as a grid of three dimensions as Radiance's getspec
 * makes it: rows from the bottom, columns from the left (the shorter side
 * spans 0..1, the longer its aspect, pixel aspect included), then the N
 * bands from the longest wavelength, at their centres. *wl gets the
 * picture's wavelength range, long then short. Errors name the file and the
 * header line. */
icg_status icg_hyperspectral_load(const char *path, icg_data **data, double wl[2], icg_error *err);

/* ---- Fonts: Radiance's polygon font files (helvet.fnt, ...) ---- */

typedef struct icg_font icg_font;

/* What a font holds for one character. The extent always takes in 128 (the
 * middle of the box), as Radiance's does; a space has no vertices. */
typedef struct {
    int vertex_count;
    int left, right, bottom, top;
} icg_font_glyph;

/* Reads a font file: glyphs `code vertex-count x y x y ...`, integers, codes
 * 1..255, coordinates 0..255 with y up, `#` comments. Errors name the file
 * and line. The font is read-only afterwards and may be shared by threads. */
icg_status icg_font_load(const char *path, icg_font **font, icg_error *err);
void icg_font_free(icg_font *font);

/* The mean width of the glyphs that have an area, in font units (Radiance's
 * width for a space and for proportional spacing). */
int icg_font_mean_width(const icg_font *font);

/* False when the font has no glyph for c; else fills *info (if not NULL). */
bool icg_font_glyph_info(const icg_font *font, unsigned char c, icg_font_glyph *info);

/* Whether (x, y), in font units (0..255 each way, y up), is inside the glyph
 * of c, decided as Radiance decides (its unit cell within the glyph's
 * extent, then even-odd crossings). False for a character without glyph. */
bool icg_font_inside(const icg_font *font, unsigned char c, double x, double y);

/* ---- Text patterns: brighttext, colortext, mixtext ---- */

typedef enum { ICG_TEXT_BRIGHT, ICG_TEXT_COLOR, ICG_TEXT_MIX } icg_text_kind;

/* A text pattern's real arguments:
 *   brighttext: A(3) R(3) D(3) foreground background [spacing]   11 or 12
 *   colortext:  A(3) R(3) D(3) fore-rgb(3) back-rgb(3) [spacing]  15 or 16
 *   mixtext:    A(3) R(3) D(3) [spacing]                           9 or 10
 * A is the upper left corner of the text, R one character to the right, D
 * one line down. brighttext's brightness fills all three of foreground and
 * background; mixtext has neither (its modifiers are strings). The spacing,
 * when given (even 0), also changes what R measures: mean glyph width plus
 * 255 |spacing| font units instead of a whole 255-unit cell. A positive
 * spacing sets the characters proportionally (each run between tabs of
 * three or more spaces takes mean width + 255 spacing a character), a
 * negative one squeezes them to their own widths, 255 |spacing| apart. */
typedef struct {
    double origin[3], right[3], down[3];
    double foreground[3], background[3];
    bool has_spacing;
    double spacing;
} icg_text_args;

/* Checks and decodes `count` reals; more than the table above are ignored,
 * as Radiance ignores them. */
icg_status icg_text_args_parse(icg_text_kind kind, const double *reals, int count, icg_text_args *args,
                               icg_error *err);

typedef struct icg_text icg_text;

/* The text of a pattern, from its string arguments (after mixtext's two
 * modifiers): `font textfile` (two strings) is the lines of the text file;
 * `font . word ...` (three or more) is one line, the words from the third
 * on joined by single spaces (the second string is not read). The caller
 * resolves the font's and the text file's paths (next to the scene file,
 * else on RAYPATH). Each constructor loads the font; the icg_text is
 * read-only afterwards, so any number of threads may test points on it.
 * Limits: lines of at most ICG_TEXT_MAX_LINE bytes, ICG_TEXT_MAX_CHARS in
 * all (a line's end counting as one), |spacing| at most
 * ICG_TEXT_MAX_SPACING. */
#define ICG_TEXT_MAX_LINE 4096
#define ICG_TEXT_MAX_CHARS (1L << 20)
#define ICG_TEXT_MAX_SPACING 100.0
icg_status icg_text_from_words(const char *font_path, const char *const *words, int word_count,
                               const icg_text_args *args, icg_text **text, icg_error *err);
icg_status icg_text_from_file(const char *font_path, const char *text_path, const icg_text_args *args,
                              icg_text **text, icg_error *err);
/* The lines given (tests, generated text); each is copied. */
icg_status icg_text_from_lines(const char *font_path, const char *const *lines, int line_count,
                               const icg_text_args *args, icg_text **text, icg_error *err);
void icg_text_free(icg_text *text);

/* Whether p, in the pattern's coordinates (after the object's transform),
 * falls on a character: the foreground (true) or the background. Lock-free,
 * a handful of edge tests per call. */
bool icg_text_inside(const icg_text *text, const double p[3]);

/* The number of lines, and line i's width in font units (for tools). */
int icg_text_line_count(const icg_text *text);
int icg_text_line_width(const icg_text *text, int line);

#endif
