/* names: the name space of src/cal: symbols, origins, loading text and files (RAYPATH), the ray's names. */
#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "base/input.h"
#include "base/hash.h"
#include "cal/cal_internal.h"

/* Grows *p (an array of *cap elements of size `size`) to hold one more than n. */
static bool grow(void **p, int32_t *cap, int32_t n, size_t size)
{
    if (n < *cap)
        return true;
    if (*cap > INT32_MAX / 4)
        return false;
    int32_t c = *cap ? *cap * 2 : 16;
    void *q = realloc(*p, (size_t)c * size);
    if (!q)
        return false;
    *p = q;
    *cap = c;
    return true;
}

icg_status icg_cal_create(icg_cal **out, icg_error *err)
{
    *out = NULL;
    icg_cal *cal = calloc(1, sizeof *cal);
    if (!cal)
        return icg_error_set(err, ICG_ERR_NOMEM, "cal: out of memory");
    for (int b = 0; b < ICG_CAL_B_COUNT; b++) {
        int32_t s = icg_cal_intern(cal, icg_cal_builtins[b].name, strlen(icg_cal_builtins[b].name));
        if (s < 0) {
            icg_cal_free(cal);
            return icg_error_set(err, ICG_ERR_NOMEM, "cal: out of memory");
        }
        cal->syms[s].builtin = b;
    }
    cal->context = -1;
    *out = cal;
    return ICG_OK;
}

icg_status icg_cal_set_context(icg_cal *cal, const char *name, icg_error *err)
{
    /* a mark, then the name with what cannot be in a name made '_' */
    char ctx[256];
    size_t n = 0;
    while (*name == '`')
        name++;
    if (*name)
        ctx[n++] = '`';
    for (; *name && n + 1 < sizeof ctx; name++)
        ctx[n++] = isalnum((unsigned char)*name) || *name == '_' || *name == '.' ? *name : '_';
    ctx[n] = '\0';
    if (!n) {
        cal->context = -1;
        return ICG_OK;
    }
    int32_t i = icg_cal_origin(cal, ctx);
    if (i < 0)
        return icg_error_set(err, ICG_ERR_NOMEM, "cal: out of memory");
    cal->context = i;
    return ICG_OK;
}

bool icg_cal_qualify(const icg_cal *cal, const char *raw, char *out, size_t size)
{
    bool local = raw[0] == '`';
    while (*raw == '`')
        raw++;
    size_t len = strlen(raw);
    bool global = !local && len > 0 && raw[len - 1] == '`';
    while (len > 0 && raw[len - 1] == '`')
        len--;
    const char *ctx = global || cal->context < 0 ? "" : cal->origins[cal->context];
    if (len + strlen(ctx) + 1 > size)
        return false;
    memcpy(out, raw, len);
    strcpy(out + len, ctx);
    return true;
}

void icg_cal_free(icg_cal *cal)
{
    if (!cal)
        return;
    for (int32_t i = 0; i < cal->nsyms; i++)
        free(cal->syms[i].name);
    for (int32_t i = 0; i < cal->norigins; i++)
        free(cal->origins[i]);
    for (int32_t i = 0; i < cal->nloaded; i++)
        free(cal->loaded[i]);
    for (int32_t i = 0; i < cal->nwarnings; i++)
        free(cal->warnings[i]);
    free(cal->nodes);
    free(cal->args);
    free(cal->defs);
    free(cal->syms);
    free(cal->table);
    free(cal->exprs);
    free(cal->origins);
    free(cal->loaded);
    free(cal);
}

static uint32_t name_hash(const char *name, size_t len)
{
    return (uint32_t)icg_hash_bytes(ICG_HASH_INIT, name, len);
}

static int32_t lookup(const icg_cal *cal, const char *name, size_t len, uint32_t *slot)
{
    if (!cal->tablesize)
        return -1;
    uint32_t mask = (uint32_t)cal->tablesize - 1, i = name_hash(name, len) & mask;
    while (cal->table[i] >= 0) {
        const char *s = cal->syms[cal->table[i]].name;
        if (strlen(s) == len && !memcmp(s, name, len))
            return cal->table[i];
        i = (i + 1) & mask;
    }
    if (slot)
        *slot = i;
    return -1;
}

static bool rehash(icg_cal *cal)
{
    int32_t size = cal->tablesize ? cal->tablesize * 2 : 256;
    int32_t *t = malloc((size_t)size * sizeof *t);
    if (!t)
        return false;
    for (int32_t i = 0; i < size; i++)
        t[i] = -1;
    free(cal->table);
    cal->table = t;
    cal->tablesize = size;
    for (int32_t s = 0; s < cal->nsyms; s++) {
        uint32_t slot;
        lookup(cal, cal->syms[s].name, strlen(cal->syms[s].name), &slot);
        t[slot] = s;
    }
    return true;
}

int32_t icg_cal_intern(icg_cal *cal, const char *name, size_t len)
{
    int32_t s = lookup(cal, name, len, NULL);
    if (s >= 0)
        return s;
    /* half full at most, so probes stay short */
    if ((cal->nsyms + 1) * 2 > cal->tablesize && !rehash(cal))
        return -1;
    if (!grow((void **)&cal->syms, &cal->capsyms, cal->nsyms, sizeof *cal->syms))
        return -1;
    char *copy = malloc(len + 1);
    if (!copy)
        return -1;
    memcpy(copy, name, len);
    copy[len] = '\0';
    uint32_t slot;
    lookup(cal, name, len, &slot);
    s = cal->nsyms++;
    cal->syms[s] = (icg_cal_sym){copy, -1, -1};
    cal->table[slot] = s;
    return s;
}

int32_t icg_cal_find(const icg_cal *cal, const char *name)
{
    return lookup(cal, name, strlen(name), NULL);
}

int32_t icg_cal_origin(icg_cal *cal, const char *origin)
{
    if (!origin)
        origin = "(string)";
    if (cal->norigins && !strcmp(cal->origins[cal->norigins - 1], origin))
        return cal->norigins - 1;
    if (!grow((void **)&cal->origins, &cal->caporigins, cal->norigins, sizeof *cal->origins))
        return -1;
    char *copy = strdup(origin);
    if (!copy)
        return -1;
    cal->origins[cal->norigins] = copy;
    return cal->norigins++;
}

int32_t icg_cal_new_node(icg_cal *cal)
{
    if (!grow((void **)&cal->nodes, &cal->capnodes, cal->nnodes, sizeof *cal->nodes))
        return -1;
    memset(&cal->nodes[cal->nnodes], 0, sizeof *cal->nodes);
    return cal->nnodes++;
}

void icg_cal_warn(icg_cal *cal, const char *fmt, ...)
{
    if (cal->nwarnings >= ICG_CAL_MAX_WARNINGS)
        return;
    char buf[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    char *copy = strdup(buf);
    if (copy)
        cal->warnings[cal->nwarnings++] = copy;
}

int icg_cal_warning_count(const icg_cal *cal)
{
    return cal->nwarnings;
}

const char *icg_cal_warning(const icg_cal *cal, int i)
{
    return i >= 0 && i < cal->nwarnings ? cal->warnings[i] : NULL;
}

bool icg_cal_defined(const icg_cal *cal, const char *name)
{
    int32_t s = icg_cal_find(cal, name);
    return s >= 0 && (cal->syms[s].def >= 0 || cal->syms[s].builtin >= 0);
}

int icg_cal_params(const icg_cal *cal, const char *name)
{
    int32_t s = icg_cal_find(cal, name);
    if (s < 0 || cal->syms[s].def < 0)
        return -1;
    return cal->defs[cal->syms[s].def].nparams;
}

icg_status icg_cal_load_string(icg_cal *cal, const char *text, const char *origin, icg_error *err)
{
    if (cal->final)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: cannot add definitions after the name space is finalized",
                             origin ? origin : "(string)");
    return icg_cal_parse_statements(cal, text, origin, err);
}

static bool is_file(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

/* Radiance's getpath: names that say where they are are taken as given. */
static bool explicit_path(const char *name)
{
    return name[0] == '/' || (name[0] == '.' && (name[1] == '/' || (name[1] == '.' && name[2] == '/')));
}

static bool find_file(const char *name, const char *dir, char *out, size_t size)
{
    if (explicit_path(name)) {
        snprintf(out, size, "%s", name);
        return is_file(out);
    }
    if (dir && *dir) {
        if ((size_t)snprintf(out, size, "%s/%s", dir, name) < size && is_file(out))
            return true;
    }
    const char *path = getenv("RAYPATH");
    if (!path || !*path)
        path = ".";
    for (const char *p = path;;) {
        const char *end = strchr(p, ':');
        size_t n = end ? (size_t)(end - p) : strlen(p);
        int w = n ? snprintf(out, size, "%.*s/%s", (int)n, p, name) : snprintf(out, size, "%s", name);
        if (w > 0 && (size_t)w < size && is_file(out))
            return true;
        if (!end)
            break;
        p = end + 1;
    }
    return false;
}

static icg_status read_all(const char *path, char **text, icg_error *err)
{
    FILE *f;
    icg_status opened = icg_input_open(path, "rb", "function file", &f, NULL, err);
    if (opened)
        return opened;
    char *buf = NULL;
    size_t n = 0, cap = 0;
    for (;;) {
        if (n + 4096 + 1 > cap) {
            cap = cap ? cap * 2 : 8192;
            char *b = realloc(buf, cap);
            if (!b) {
                free(buf);
                fclose(f);
                return icg_error_set(err, ICG_ERR_NOMEM, "%s: out of memory reading it", path);
            }
            buf = b;
        }
        size_t r = fread(buf + n, 1, cap - n - 1, f);
        n += r;
        if (n > (size_t)ICG_CAL_MAX_FILE) {
            free(buf);
            fclose(f);
            return icg_error_set(err, ICG_ERR_INPUT, "%s: larger than %ld MB, not a function file", path,
                                 ICG_CAL_MAX_FILE >> 20);
        }
        if (r == 0)
            break;
    }
    bool bad = ferror(f);
    fclose(f);
    if (bad) {
        free(buf);
        return icg_error_set(err, ICG_ERR_IO, "%s: read error", path);
    }
    buf[n] = '\0';
    if (memchr(buf, '\0', n)) {
        free(buf);
        return icg_error_set(err, ICG_ERR_INPUT, "%s: contains NUL bytes, not a function file", path);
    }
    *text = buf;
    return ICG_OK;
}

icg_status icg_cal_load_file(icg_cal *cal, const char *name, const char *dir, icg_error *err)
{
    if (cal->final)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: cannot add definitions after the name space is finalized",
                             name);
    char path[PATH_MAX];
    const char *own = icg_cal_builtin_file(name);
    if (!find_file(name, dir, path, sizeof path) && own) { /* icgrid's own, loaded once too */
        char key[PATH_MAX];
        snprintf(key, sizeof key, "(icgrid's %s)", name);
        for (int32_t i = 0; i < cal->nloaded; i++)
            if (!strcmp(cal->loaded[i], key))
                return ICG_OK;
        char *copy = strdup(key);
        if (!copy || !grow((void **)&cal->loaded, &cal->caploaded, cal->nloaded, sizeof *cal->loaded)) {
            free(copy);
            return icg_error_set(err, ICG_ERR_NOMEM, "%s: out of memory", name);
        }
        cal->loaded[cal->nloaded++] = copy;
        return icg_cal_parse_statements(cal, own, key, err);
    }
    if (!find_file(name, dir, path, sizeof path)) {
        const char *rp = getenv("RAYPATH");
        return icg_error_set(err, ICG_ERR_INPUT, "cannot find function file '%s'%s%s%s (RAYPATH=%s)", name,
                             dir ? " in " : "", dir ? dir : "", dir ? " or" : "", rp && *rp ? rp : ". (unset)");
    }
    char real[PATH_MAX];
    if (!realpath(path, real))
        snprintf(real, sizeof real, "%s", path);
    for (int32_t i = 0; i < cal->nloaded; i++)
        if (!strcmp(cal->loaded[i], real))
            return ICG_OK; /* once per name space, as Radiance's reference count does */
    char *text = NULL;
    icg_status st = read_all(path, &text, err);
    if (st)
        return st;
    char *copy = strdup(real);
    if (!copy || !grow((void **)&cal->loaded, &cal->caploaded, cal->nloaded, sizeof *cal->loaded)) {
        free(copy);
        free(text);
        return icg_error_set(err, ICG_ERR_NOMEM, "%s: out of memory", path);
    }
    cal->loaded[cal->nloaded++] = copy;
    st = icg_cal_parse_statements(cal, text, path, err);
    free(text);
    return st;
}

icg_status icg_cal_load_ray_names(icg_cal *cal, icg_error *err)
{
    if (cal->ray_names)
        return ICG_OK;
    static const char names[] = "Dx=$1;Dy=$2;Dz=$3;Nx=$4;Ny=$5;Nz=$6;Px=$7;Py=$8;Pz=$9;"
                                "T=$10;Ts=$25;Rdot=$11;S=$12;Tx=$13;Ty=$14;Tz=$15;"
                                "Ix=$16;Iy=$17;Iz=$18;Jx=$19;Jy=$20;Jz=$21;Kx=$22;Ky=$23;Kz=$24;"
                                "Lu=$26;Lv=$27;";
    icg_status st = icg_cal_load_string(cal, names, "(ray names)", err);
    if (st)
        return st;
    cal->ray_names = true;
    /* Radiance's own library where RAYPATH has it (so a user's edited copy
     * counts), else icgrid's, which defines the same names */
    char path[4096];
    if (find_file("rayinit.cal", NULL, path, sizeof path))
        return icg_cal_load_file(cal, path, NULL, err);
    return icg_cal_load_string(cal, icg_cal_library, "(icgrid's function library)", err);
}
