/* patterns.c: the scene's patterns and textures, compiled once the whole
 * scene is read (every .cal file in the context of its name, as Radiance's
 * func.c loads them; the data files; the pictures as grids of their
 * pixels; the hyperspectral pictures; the constant spectra turned to RGB),
 * then evaluated per hit: the channels Radiance gives a function (Dx..Dz,
 * Nx..Nz, Px..Pz in the pattern's coordinates, T, Rdot, S, ...) and the
 * pattern's real arguments. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "image/image.h"
#include "scene_internal.h"

struct icg_compiled_pattern {
    icg_cal_expr expr[ICG_PATTERN_MAX_EXPR];
    icg_cal_expr func[3];   /* *data, *pict: the functions of the interpolated values */
    bool func_of_three[3];  /* a function of r, g, b together (Radiance: when it takes 3 arguments) */
    icg_data *data[3];      /* brightdata: [0]; colordata and colorpict: r, g, b */
    icg_text *text;         /* text patterns */
    double rgb[3];          /* spectrum, specfile: their colour */
    double wl[2];           /* specfunc: the range sampled (short, long); specpict: the picture's (long, short) */
    int bands;              /* specfunc: the number of bands sampled */
    double band_step;       /* specfunc: their width, nm */
};

/* specdata: at most this many wavelengths in its data file (a spectrum per hit on the stack) */
#define SPECDATA_MAX_WAVELENGTHS 1024

/* specfunc's sub-samples per band: Radiance jitters one sample in the
 * middle 90% of each band (frandom), so a frame's colours would flicker;
 * icgrid takes the mean of this many samples evenly over that middle 90%
 * instead, which is what Radiance's value is on average. */
#define SPECFUNC_SUBSAMPLES 8

/* spectrum and specfile: their colour, once. */
static icg_status constant_spectrum(const icg_pattern *p, icg_compiled_pattern *c, icg_error *err)
{
    if (p->type == ICG_PATTERN_SPECTRUM) { /* nmA nmB v1 .. vn: values at band centres from nmA to nmB */
        int n = p->arg_count - 2;
        double half = 0.5 * (p->args[1] - p->args[0]) / (n - 1);
        icg_spectrum_to_rgb(p->args + 2, n, p->args[0] - half, p->args[1] + half, c->rgb);
        return ICG_OK;
    }
    icg_data *d = NULL;
    icg_status st = icg_data_load(p->files[0], &d, err);
    if (st)
        return st;
    if (d->dims != 1) {
        icg_data_free(d);
        return icg_error_set(err, ICG_ERR_INPUT, "%s: specfile's data file has one dimension (wavelength), this has %d",
                             p->files[0], d->dims);
    }
    /* its values at even steps over its range, each the centre of a band (a
       file that lists its points: twice as many steps, as Radiance 6 means to) */
    const icg_data_dim *dim = &d->dim[0];
    int n = dim->points ? 2 * dim->count : dim->count;
    double step = dim->size / (n - 1), lo = dim->origin - 0.5 * step, hi = dim->origin + dim->size + 0.5 * step;
    if (!icg_spectrum_visible(lo, hi)) {
        icg_data_free(d);
        return icg_error_set(err, ICG_ERR_INPUT, "%s: its wavelengths %g to %g nm miss 380 to 780 nm, all that "
                             "Radiance's RGB sees", p->files[0], fmin(lo, hi), fmax(lo, hi));
    }
    double *v = malloc((size_t)n * sizeof *v);
    if (!v) {
        icg_data_free(d);
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
    }
    for (int i = 0; i < n; i++) {
        double wl = dim->origin + i * step;
        v[i] = icg_data_value(d, &wl);
    }
    icg_spectrum_to_rgb(v, n, lo, hi, c->rgb);
    free(v);
    icg_data_free(d);
    return ICG_OK;
}

/* specfunc's bands: as Radiance 6, the range clipped to 380..780, in 24
 * bands or bands of 400/12 nm where those are wider. */
static void specfunc_bands(const icg_pattern *p, icg_compiled_pattern *c)
{
    double lo = fmax(fmin(p->args[0], p->args[1]), ICG_SPECTRUM_WL_SHORT);
    double hi = fmin(fmax(p->args[0], p->args[1]), ICG_SPECTRUM_WL_LONG);
    double step = fmax((hi - lo) / ICG_SPECTRUM_MAX_BANDS, (ICG_SPECTRUM_WL_LONG - ICG_SPECTRUM_WL_SHORT) / 12);
    c->wl[0] = lo;
    c->wl[1] = hi;
    c->band_step = step;
    c->bands = (int)((hi - lo) / step + 0.1);
    if (c->bands < 1)
        c->bands = 1;
}

/* A picture as Radiance's getpict makes it a data grid: rows from the
 * bottom, columns from the left, the shorter side spanning 0..1 and the
 * longer its aspect, grid points at the pixel centres of the first and
 * last rows and columns. */
static icg_status picture_data(const char *path, icg_data *rgb[3], icg_error *err)
{
    icg_image img;
    icg_status st = icg_image_read_rgbe(&img, path, err);
    if (st)
        return st;
    if (img.width < 2 || img.height < 2) {
        icg_image_free(&img);
        return icg_error_set(err, ICG_ERR_INPUT, "%s: a picture for colorpict needs at least 2 x 2 pixels", path);
    }
    double ysize = 1, xsize = 1;
    if (img.width <= img.height)
        ysize = (double)img.height / img.width;
    else
        xsize = (double)img.width / img.height;
    for (int c = 0; c < 3; c++) {
        icg_data *d = calloc(1, sizeof *d);
        if (d)
            d->values = malloc((size_t)img.width * img.height * sizeof *d->values);
        if (!d || !d->values) {
            free(d);
            icg_image_free(&img);
            return icg_error_set(err, ICG_ERR_NOMEM, "out of memory for the picture %s", path);
        }
        d->dims = 2;
        d->dim[0] = (icg_data_dim){.origin = 0, .size = ysize, .count = img.height};
        d->dim[1] = (icg_data_dim){.origin = 0, .size = xsize, .count = img.width};
        d->value_count = (long)img.width * img.height;
        for (int y = 0; y < img.height; y++) /* icg_image's rows run from the top */
            for (int x = 0; x < img.width; x++)
                d->values[(size_t)y * img.width + x] =
                    img.rgb[3 * ((size_t)(img.height - 1 - y) * img.width + x) + c];
        rgb[c] = d;
    }
    icg_image_free(&img);
    return ICG_OK;
}

static icg_status compile_text(const icg_pattern *p, icg_compiled_pattern *c, icg_error *err)
{
    icg_text_args args;
    icg_status st = icg_text_args_parse(p->type == ICG_PATTERN_MIXTEXT ? ICG_TEXT_MIX
                                        : p->arg_count >= 15            ? ICG_TEXT_COLOR
                                                                        : ICG_TEXT_BRIGHT,
                                        p->args, p->arg_count, &args, err);
    if (st)
        return st;
    if (p->text) {
        const char *line = p->text;
        return icg_text_from_lines(p->files[0], &line, 1, &args, &c->text, err);
    }
    return icg_text_from_file(p->files[0], p->files[1], &args, &c->text, err);
}

static icg_status compile_one(icg_scene *s, const icg_pattern *p, icg_compiled_pattern *c, const char *dir,
                              icg_error *err)
{
    if (p->type == ICG_PATTERN_TEXT || p->type == ICG_PATTERN_MIXTEXT)
        return compile_text(p, c, err);
    /* Radiance names a file's context after the file, without .cal */
    char context[sizeof p->calfile] = "";
    if (p->calfile[0]) {
        snprintf(context, sizeof context, "%s", p->calfile);
        size_t n = strlen(context);
        if (n > 4 && !strcmp(context + n - 4, ".cal"))
            context[n - 4] = '\0';
    }
    icg_status st = icg_cal_set_context(s->cal, context, err);
    if (!st && p->calfile[0])
        st = icg_cal_load_file(s->cal, p->calfile, dir, err);
    for (int k = 0; !st && k < p->expr_count; k++)
        st = icg_cal_compile(s->cal, p->expr[k], p->origin, &c->expr[k], err);
    for (int k = 0; !st && k < p->func_count; k++) {
        st = icg_cal_compile(s->cal, p->funcs[k], p->origin, &c->func[k], err);
        /* Radiance's fundefined: the definition in the file's context, else the global one */
        char qualified[sizeof p->funcs[k] + sizeof context + 2];
        snprintf(qualified, sizeof qualified, "%s`%s", p->funcs[k], context);
        int params = context[0] ? icg_cal_params(s->cal, qualified) : -1;
        if (params < 0)
            params = icg_cal_params(s->cal, p->funcs[k]);
        c->func_of_three[k] = params >= 3;
    }
    if (!st && (p->type == ICG_PATTERN_SPECTRUM || p->type == ICG_PATTERN_SPECFILE))
        st = constant_spectrum(p, c, err);
    else if (!st && p->type == ICG_PATTERN_SPECFUNC)
        specfunc_bands(p, c);
    else if (!st && p->type == ICG_PATTERN_SPECPICT)
        st = icg_hyperspectral_load(p->files[0], &c->data[0], c->wl, err);
    else if (!st && (p->type == ICG_PATTERN_COLORPICT || p->type == ICG_PATTERN_MIXPICT))
        st = picture_data(p->files[0], c->data, err);
    else
        for (int k = 0; !st && k < 3 && p->files[k][0]; k++)
            st = icg_data_load(p->files[k], &c->data[k], err);
    int dims = c->data[0] ? c->data[0]->dims : 0;
    bool data = p->type == ICG_PATTERN_BRIGHTDATA || p->type == ICG_PATTERN_COLORDATA || p->type == ICG_PATTERN_MIXDATA;
    if (!st && data && dims != p->expr_count)
        st = icg_error_set(err, ICG_ERR_INPUT, "%s: its data file has %d dimension%s but %d coordinate%s given",
                           p->files[0], dims, dims == 1 ? "" : "s", p->expr_count, p->expr_count == 1 ? " is" : "s are");
    if (!st && p->type == ICG_PATTERN_SPECDATA) { /* coordinates, then wavelength */
        const icg_data_dim *w = &c->data[0]->dim[dims - 1];
        double step = w->size / (w->count - 1);
        if (dims < 2)
            st = icg_error_set(err, ICG_ERR_INPUT, "%s: specdata's data file needs 2 or more dimensions, the last "
                               "wavelength; it has 1", p->files[0]);
        else if (dims - 1 != p->expr_count)
            st = icg_error_set(err, ICG_ERR_INPUT, "%s: its data file has %d dimensions, so %d coordinate%s before "
                               "wavelength, but %d %s given", p->files[0], dims, dims - 1, dims == 2 ? "" : "s",
                               p->expr_count, p->expr_count == 1 ? "is" : "are");
        else if (w->count > SPECDATA_MAX_WAVELENGTHS)
            st = icg_error_set(err, ICG_ERR_INPUT, "%s: %d wavelengths, more than %d", p->files[0], w->count,
                               SPECDATA_MAX_WAVELENGTHS);
        else if (!icg_spectrum_visible(w->origin - 0.5 * step, w->origin + w->size + 0.5 * step))
            st = icg_error_set(err, ICG_ERR_INPUT, "%s: its wavelengths %g to %g nm (its last dimension) miss 380 to "
                               "780 nm, all that Radiance's RGB sees", p->files[0],
                               fmin(w->origin, w->origin + w->size), fmax(w->origin, w->origin + w->size));
    }
    if (!st && p->type == ICG_PATTERN_SPECPICT && !icg_spectrum_visible(c->wl[0], c->wl[1]))
        st = icg_error_set(err, ICG_ERR_INPUT, "%s: its wavelengths %g to %g nm miss 380 to 780 nm, all that "
                           "Radiance's RGB sees", p->files[0], c->wl[1], c->wl[0]);
    for (int k = 1; !st && p->type == ICG_PATTERN_COLORDATA && k < 3; k++)
        if (c->data[k]->dims != dims)
            st = icg_error_set(err, ICG_ERR_INPUT, "%s and %s have different dimensions", p->files[0], p->files[k]);
    icg_status back = icg_cal_set_context(s->cal, "", err);
    return st ? st : back;
}

icg_status icg_scene_compile_patterns(icg_scene *s, icg_error *err)
{
    if (s->pattern_count == 0)
        return ICG_OK;
    s->compiled = calloc((size_t)s->pattern_count, sizeof *s->compiled);
    icg_status st = s->compiled ? icg_cal_create(&s->cal, err) : icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
    if (!st)
        st = icg_cal_load_ray_names(s->cal, err);
    for (int i = 0; !st && i < s->pattern_count; i++) {
        const icg_pattern *p = &s->patterns[i];
        if ((st = compile_one(s, p, &s->compiled[i], p->dir, err)))
            st = icg_error_prefix(err, "%s: %s: ", p->origin, p->name);
    }
    if (!st && (st = icg_cal_finalize(s->cal, err)))
        st = icg_error_prefix(err, "the scene's functions: ");
    return st;
}

void icg_scene_free_patterns(icg_scene *s)
{
    for (int i = 0; s->compiled && i < s->pattern_count; i++) {
        for (int k = 0; k < 3; k++)
            icg_data_free(s->compiled[i].data[k]);
        icg_text_free(s->compiled[i].text);
    }
    free(s->compiled);
    icg_cal_free(s->cal);
}

icg_status icg_scene_cal_state_create(const icg_scene *s, icg_cal_state **state, icg_error *err)
{
    *state = NULL;
    return s->cal ? icg_cal_state_create(s->cal, state, err) : ICG_OK;
}

/* The channels Radiance's chanvalue gives: the ray in the pattern's
 * coordinates (to_pattern, row-vector form, and its scale). */
static void set_channels(const icg_pattern *p, const icg_pattern_ray *r, double ch[ICG_CAL_RAY_CHANNELS])
{
    const double(*m)[4] = p->to_pattern;
    double sca = p->scale;
    for (int j = 0; j < 3; j++) {
        ch[j] = (r->dir[0] * m[0][j] + r->dir[1] * m[1][j] + r->dir[2] * m[2][j]) / sca;
        ch[3 + j] = (r->normal[0] * m[0][j] + r->normal[1] * m[1][j] + r->normal[2] * m[2][j]) / sca;
        ch[6 + j] = r->pos[0] * m[0][j] + r->pos[1] * m[1][j] + r->pos[2] * m[2][j] + m[3][j];
        ch[12 + j] = m[3][j];
        ch[15 + j] = m[0][j] / sca;
        ch[18 + j] = m[1][j] / sca;
        ch[21 + j] = m[2][j] / sca;
    }
    ch[9] = r->dist * sca;
    double rdot = -(r->dir[0] * r->normal[0] + r->dir[1] * r->normal[1] + r->dir[2] * r->normal[2]);
    ch[10] = rdot < -1 ? -1 : rdot > 1 ? 1 : rdot;
    ch[11] = sca;
    ch[24] = r->dist * sca;
    ch[25] = r->uv[0];
    ch[26] = r->uv[1];
}

/* A text's foreground or background, channel k: colortext gives three
 * reals each, brighttext one. */
static double icg_text_colour(const icg_pattern *p, bool fore, int k)
{
    bool colour = p->arg_count >= 15;
    int at = 9 + (fore ? 0 : colour ? 3 : 1) + (colour ? k : 0);
    return at < p->arg_count ? p->args[at] : 0;
}

/* A mixture's coefficient, bounded to [0, 1] as Radiance's raymixture does. */
static double coefficient(const icg_scene *s, int i, const icg_pattern_ray *r, icg_cal_state *state)
{
    const icg_pattern *p = &s->patterns[i];
    const icg_compiled_pattern *c = &s->compiled[i];
    double ch[ICG_CAL_RAY_CHANNELS];
    set_channels(p, r, ch);
    icg_cal_env env = {ch, ICG_CAL_RAY_CHANNELS, p->args, p->arg_count};
    icg_cal_state_new_ray(state);
    double coef = 0, pt[ICG_DATA_MAX_DIMS];
    if (p->type == ICG_PATTERN_MIXTEXT) {
        double at[3] = {ch[6], ch[7], ch[8]};
        coef = icg_text_inside(c->text, at) ? 1 : 0;
    } else if (p->type == ICG_PATTERN_MIXFUNC) {
        coef = icg_cal_eval(s->cal, c->expr[0], state, &env);
    } else if (p->type == ICG_PATTERN_MIXDATA) {
        for (int k = 0; k < p->expr_count; k++)
            pt[k] = icg_cal_eval(s->cal, c->expr[k], state, &env);
        double d = icg_data_value(c->data[0], pt);
        coef = icg_cal_call(s->cal, c->func[0], &d, 1, state, &env);
    } else if (p->type == ICG_PATTERN_MIXPICT) {
        pt[1] = icg_cal_eval(s->cal, c->expr[0], state, &env);
        pt[0] = icg_cal_eval(s->cal, c->expr[1], state, &env);
        double rgb[3];
        for (int k = 0; k < 3; k++)
            rgb[k] = icg_data_value(c->data[k], pt);
        coef = icg_cal_call(s->cal, c->func[0], rgb, 3, state, &env);
    }
    return isfinite(coef) ? fmin(1, fmax(0, coef)) : 0;
}

double icg_scene_mixture_coefficient(const icg_scene *s, const icg_material *mixture, const icg_pattern_ray *ray,
                                     icg_cal_state *state)
{
    return state ? coefficient(s, mixture->mix_coef, ray, state) : 0.5;
}

static void apply_chain(const icg_scene *s, int pattern, const icg_pattern_ray *ray, icg_cal_state *state,
                        float color[3], float pert[3], int depth);

/* specfunc: the function of wavelength, band by band from the short end, each
 * band the mean of SPECFUNC_SUBSAMPLES values over its middle 90%. */
static void spectral_function(const icg_scene *s, const icg_compiled_pattern *c, icg_cal_state *state,
                              const icg_cal_env *env, double rgb[3])
{
    double v[ICG_SPECTRUM_MAX_BANDS];
    double lo = c->wl[0], hi = c->wl[1], step = c->band_step;
    int n = c->bands;
    for (int i = 0; i < n; i++) {
        double centre = hi - (n - i - 0.5) * step, sum = 0;
        for (int j = 0; j < SPECFUNC_SUBSAMPLES; j++) {
            double wl = centre + 0.9 * step * ((j + 0.5) / SPECFUNC_SUBSAMPLES - 0.5);
            sum += icg_cal_call(s->cal, c->func[0], &wl, 1, state, env);
        }
        v[i] = sum / SPECFUNC_SUBSAMPLES;
    }
    icg_spectrum_to_rgb(v, n, lo, hi, rgb);
}

/* specdata and specpict: the spectrum at the coordinates (specpict: u, v),
 * then the function of (value, wavelength) at each wavelength of the data. */
static void spectral_data(const icg_scene *s, const icg_pattern *p, const icg_compiled_pattern *c,
                          icg_cal_state *state, const icg_cal_env *env, double rgb[3])
{
    const icg_data *d = c->data[0];
    double pt[ICG_DATA_MAX_DIMS];
    if (p->type == ICG_PATTERN_SPECPICT) {
        pt[1] = icg_cal_eval(s->cal, c->expr[0], state, env); /* u runs along the rows */
        pt[0] = icg_cal_eval(s->cal, c->expr[1], state, env);
    } else {
        for (int k = 0; k < p->expr_count; k++)
            pt[k] = icg_cal_eval(s->cal, c->expr[k], state, env);
    }
    const icg_data_dim *w = &d->dim[d->dims - 1];
    int n = w->count;
    double vec[SPECDATA_MAX_WAVELENGTHS], v[SPECDATA_MAX_WAVELENGTHS];
    float fvec[SPECDATA_MAX_WAVELENGTHS];
    icg_data_vector(d, pt, vec);
    icg_data along = {.dims = 1, .dim = {*w}, .values = fvec, .value_count = n}; /* listed wavelengths */
    if (w->points)
        for (int i = 0; i < n; i++)
            fvec[i] = (float)vec[i];
    double step = w->size / (n - 1);
    for (int i = 0; i < n; i++) {
        double arg[2] = {vec[i], w->origin + i * step}; /* evenly spaced, as Radiance samples */
        if (w->points)
            arg[0] = icg_data_value(&along, &arg[1]);
        v[i] = icg_cal_call(s->cal, c->func[0], arg, 2, state, env);
    }
    icg_spectrum_to_rgb(v, n, w->origin - 0.5 * step, w->origin + w->size + 0.5 * step, rgb);
}

static void apply_one(const icg_scene *s, int i, const icg_pattern_ray *r, icg_cal_state *state, float color[3],
                      float pert[3], int depth)
{
    const icg_pattern *p = &s->patterns[i];
    const icg_compiled_pattern *c = &s->compiled[i];
    if (p->type == ICG_PATTERN_MIXFUNC || p->type == ICG_PATTERN_MIXDATA || p->type == ICG_PATTERN_MIXPICT ||
        p->type == ICG_PATTERN_MIXTEXT) {
        /* a mixture of patterns: each side's colour and perturbation, weighed (void: no change) */
        double coef = coefficient(s, i, r, state);
        float side_color[2][3], side_pert[2][3];
        for (int k = 0; k < 2; k++) {
            for (int j = 0; j < 3; j++)
                side_color[k][j] = 1, side_pert[k][j] = 0;
            if (p->mix_pattern[k] >= 0 && depth < 8)
                apply_chain(s, p->mix_pattern[k], r, state, side_color[k], side_pert[k], depth + 1);
        }
        for (int j = 0; j < 3; j++) {
            color[j] *= (float)(coef * side_color[0][j] + (1 - coef) * side_color[1][j]);
            pert[j] += (float)(coef * side_pert[0][j] + (1 - coef) * side_pert[1][j]);
        }
        return;
    }
    double ch[ICG_CAL_RAY_CHANNELS];
    set_channels(p, r, ch);
    icg_cal_env env = {ch, ICG_CAL_RAY_CHANNELS, p->args, p->arg_count};
    icg_cal_state_new_ray(state);
    double v[3] = {1, 1, 1}, pt[ICG_DATA_MAX_DIMS];
    switch (p->type) {
    case ICG_PATTERN_MIXFUNC:
    case ICG_PATTERN_MIXDATA:
    case ICG_PATTERN_MIXPICT:
    case ICG_PATTERN_MIXTEXT:
        break; /* above */
    case ICG_PATTERN_TEXT: {
        double at[3] = {ch[6], ch[7], ch[8]};
        bool fore = icg_text_inside(c->text, at);
        for (int k = 0; k < 3; k++) /* the arguments past origin, right and down: fore, then back */
            v[k] = icg_text_colour(p, fore, k);
        break;
    }
    case ICG_PATTERN_BRIGHTFUNC:
        v[0] = v[1] = v[2] = icg_cal_eval(s->cal, c->expr[0], state, &env);
        break;
    case ICG_PATTERN_COLORFUNC:
        for (int k = 0; k < 3; k++)
            v[k] = icg_cal_eval(s->cal, c->expr[k], state, &env);
        break;
    case ICG_PATTERN_BRIGHTDATA: {
        for (int k = 0; k < p->expr_count; k++)
            pt[k] = icg_cal_eval(s->cal, c->expr[k], state, &env);
        double d = icg_data_value(c->data[0], pt);
        v[0] = v[1] = v[2] = icg_cal_call(s->cal, c->func[0], &d, 1, state, &env);
        break;
    }
    case ICG_PATTERN_COLORDATA:
    case ICG_PATTERN_COLORPICT: {
        if (p->type == ICG_PATTERN_COLORDATA) {
            for (int k = 0; k < p->expr_count; k++)
                pt[k] = icg_cal_eval(s->cal, c->expr[k], state, &env);
        } else {
            pt[1] = icg_cal_eval(s->cal, c->expr[0], state, &env); /* u runs along the rows */
            pt[0] = icg_cal_eval(s->cal, c->expr[1], state, &env);
        }
        double rgb[3];
        for (int k = 0; k < 3; k++)
            rgb[k] = icg_data_value(c->data[k], pt);
        for (int k = 0; k < 3; k++) /* each channel's function, of its own value or of all three */
            v[k] = c->func_of_three[k] ? icg_cal_call(s->cal, c->func[k], rgb, 3, state, &env)
                                       : icg_cal_call(s->cal, c->func[k], &rgb[k], 1, state, &env);
        break;
    }
    case ICG_PATTERN_SPECTRUM:
    case ICG_PATTERN_SPECFILE:
        for (int k = 0; k < 3; k++)
            v[k] = c->rgb[k];
        break;
    case ICG_PATTERN_SPECFUNC:
        spectral_function(s, c, state, &env, v);
        break;
    case ICG_PATTERN_SPECDATA:
    case ICG_PATTERN_SPECPICT:
        spectral_data(s, p, c, state, &env, v);
        break;
    case ICG_PATTERN_TEXFUNC: {
        double d[3];
        for (int k = 0; k < 3; k++)
            d[k] = icg_cal_eval(s->cal, c->expr[k], state, &env);
        /* back to the world: by the inverse of to_pattern's rotation, over its scale */
        for (int k = 0; k < 3; k++)
            pert[k] += (float)((d[0] * p->from_pattern[0][k] + d[1] * p->from_pattern[1][k] +
                                d[2] * p->from_pattern[2][k]) * p->scale);
        return;
    }
    }
    for (int k = 0; k < 3; k++)
        color[k] *= isfinite(v[k]) ? (float)v[k] : 0.0f;
}

static void apply_chain(const icg_scene *s, int pattern, const icg_pattern_ray *ray, icg_cal_state *state,
                        float color[3], float pert[3], int depth)
{
    /* from the material's own modifier outwards, as Radiance's raytexture */
    for (int i = pattern, guard = 0; i >= 0 && guard < s->pattern_count; i = s->patterns[i].modifier, guard++)
        apply_one(s, i, ray, state, color, pert, depth);
}

void icg_scene_pattern_apply(const icg_scene *s, int pattern, const icg_pattern_ray *ray, icg_cal_state *state,
                             float color[3], float pert[3])
{
    if (state) /* NULL: a path that only asks where light can go (the virtual sources' pretest) */
        apply_chain(s, pattern, ray, state, color, pert, 0);
}

icg_pattern_ray icg_pattern_ray_at(const icg_hit *hit, const float dir[3])
{
    icg_pattern_ray pr = {.dist = hit->t, .uv = {hit->uv[0], hit->uv[1]}};
    memcpy(pr.pos, hit->pos, sizeof pr.pos);
    memcpy(pr.dir, dir, sizeof pr.dir);
    memcpy(pr.normal, hit->shading_normal, sizeof pr.normal);
    return pr;
}
