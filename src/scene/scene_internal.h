/* scene_internal: the scene's storage and the builder calls shared by the
 * parser, the mesh importer and the Embree set-up. Private to src/scene/. */
#ifndef ICG_SCENE_INTERNAL_H
#define ICG_SCENE_INTERNAL_H

#include <cglm/types.h>
#include <embree3/rtcore.h>

#include "scene.h"

#define ICG_XFORM_NAME_MAX 256
#define ICG_SCENE_PATH_MAX 4096

/* What the enclosing !xform commands do to the primitives read under them:
 * an affine transform (world = m * local) plus what the parser needs to
 * transform radii and orientation, and xform's renaming options. */
typedef struct {
    mat4 m;              /* column-major: m[col][row]; cglm's own type, so its alignment is the one its
                            SIMD code needs and clang sees it (-Walign-mismatch) */
    float scale;         /* uniform scale factor, > 0 (xform allows only uniform scale) */
    bool mirrored;       /* determinant < 0: polygon vertex order is reversed */
    bool inverted;       /* xform -I: surfaces turned inside out (polygons reversed, spheres
                            become bubbles, ...) */
    char modifier[ICG_XFORM_NAME_MAX]; /* xform -m: the modifier of every surface, "" to keep
                                          theirs (the outermost -m wins) */
    char prefix[ICG_XFORM_NAME_MAX];   /* xform -n: prefix of surface names ("outer.inner"), or "" */
} icg_xform;

/* One entry of the modifiers' name space: materials and patterns share it,
 * and the latest definition of a name is the one a later primitive names. */
typedef struct {
    char name[64];
    bool is_pattern;
    int index;               /* into materials or patterns */
} icg_modifier_name;

typedef struct icg_compiled_pattern icg_compiled_pattern;

/* Geometry shared between placements (instances.c): the triangles of one
 * mesh or octree file in its own coordinates, kept in an icg_scene used only
 * for its vertex and triangle arrays (so the same builders fill it), whose
 * triangle_material holds material slots: the file's materials by position
 * (own_materials), or one slot, the placing primitive's modifier. */
typedef struct {
    char path[ICG_SCENE_PATH_MAX];
    bool own_materials;
    icg_scene *geometry;
    int slot_count;
    unsigned char *slot_used;   /* slots some triangle uses */
    bool shareable;             /* false when a triangle's material is named from outside the file */
    RTCScene rtc;               /* its BVH, which every placement instances */
    float lo[3], hi[3];         /* bounds in its own coordinates */
} icg_prototype;

/* One placement of a prototype: an Embree instance. */
typedef struct {
    int prototype;
    icg_xform xf;               /* its coordinates -> world */
    int *material;              /* slot -> the scene's material for this placement */
} icg_instance;

struct icg_scene {
    RTCDevice device;
    RTCScene rtc;
    icg_cal *cal;               /* the function language's name space of every pattern (patterns.c) */
    icg_compiled_pattern *compiled; /* one per pattern */

    icg_material *materials;
    int material_count, material_cap;
    icg_pattern *patterns;
    int pattern_count, pattern_cap;
    icg_modifier_name *modifiers;
    int modifier_count, modifier_cap;

    float *vertices;            /* xyz per vertex, world space */
    float *vertex_normals;      /* xyz per vertex, zero where the input gave none */
    float *vertex_uv;           /* (u, v) per vertex for patterns (meshes' local coordinates), else zero */
    size_t vertex_count, vertex_cap;
    uint32_t *triangles;        /* 3 vertex indices per triangle */
    int *triangle_material;
    bool *triangle_smooth;      /* use vertex normals */
    int *triangle_light;        /* light index or -1 */
    size_t triangle_count, triangle_cap;

    icg_quadric *quadrics;
    int *quadric_light;
    size_t quadric_count, quadric_cap;

    icg_distant *distants;
    int distant_count, distant_cap;

    icg_mirror *mirrors;        /* planar mirrors (mirrors.c) */
    int mirror_count, mirror_cap;

    icg_light *lights;          /* sampled emitters (light_table.c) */
    int light_count;

    float lo[3], hi[3];
    uint64_t hash;
    uint64_t bytes_read, max_bytes;   /* what the load has read, and its cap (0: none) */
    uint64_t primitives, max_primitives; /* primitives added, and their cap (0: none) */
    bool allow_commands;        /* run inline commands that are not built in (--allow-commands) */
    int name_spaces;            /* private name spaces made so far (meshes' and instances' materials) */
    int instance_depth;         /* instances being read inside one another */
    unsigned triangle_geom, quadric_geom;   /* Embree geometry IDs, RTC_INVALID_GEOMETRY_ID if none */

    icg_prototype *prototypes;  /* shared geometry of meshes and octrees placed (instances.c) */
    int prototype_count, prototype_cap;
    icg_instance *instances;
    int instance_count, instance_cap;
    int *geom_instance;         /* Embree geometry ID -> instance, or -1 */
    unsigned geom_instance_count;
};

/* Fails, saying so, when a point (world space) is not finite or lies beyond
 * ICG_COORD_MAX. */
icg_status icg_check_point(const float p[3], icg_error *err);

/* Builders; each returns ICG_ERR_NOMEM on allocation failure. */
icg_status icg_scene_add_material(icg_scene *s, const icg_material *m, icg_error *err);
/* Index of the material of that name, or -1 when there is none or the
 * latest modifier of that name is a pattern. */
int icg_scene_find_material(const icg_scene *s, const char *name);
/* The same for patterns. */
int icg_scene_find_pattern(const icg_scene *s, const char *name);
icg_status icg_scene_add_pattern(icg_scene *s, const icg_pattern *p, icg_error *err);
/* Reads a pattern primitive (pattern_parse.c); `modifier` is the pattern
 * modifying it or -1. */
icg_status icg_pattern_parse(icg_scene *s, const char *type, const char *name, int modifier, int nstr,
                             const char *const *strs, int nreal, const double *reals, const char *file, int line,
                             const char *dir, const icg_xform *xf, icg_error *err);
bool icg_pattern_type_known(const char *type);
/* Compiles every pattern once the scene is read (patterns.c), and frees that. */
icg_status icg_scene_compile_patterns(icg_scene *s, icg_error *err);
void icg_scene_free_patterns(icg_scene *s);
/* Room for that many more vertices and triangles, exactly. */
icg_status icg_scene_reserve(icg_scene *s, size_t vertices, size_t triangles, icg_error *err);
icg_status icg_scene_add_vertex(icg_scene *s, const float p[3], const float *normal,
                                uint32_t *index, icg_error *err);
icg_status icg_scene_add_triangle(icg_scene *s, uint32_t a, uint32_t b, uint32_t c,
                                  int material, bool smooth, icg_error *err);
icg_status icg_scene_add_quadric(icg_scene *s, const icg_quadric *q, icg_error *err);
/* A planar mirror: triangles [first, first + count) of one polygon, or a ring. */
icg_status icg_scene_add_mirror_polygon(icg_scene *s, size_t first, size_t count, icg_error *err);
icg_status icg_scene_add_mirror_ring(icg_scene *s, int quadric, icg_error *err);
icg_status icg_scene_add_distant(icg_scene *s, const icg_distant *d, icg_error *err);

/* Triangulates a planar polygon (convex or concave) of n world-space points.
 * Fails with a message (without file:line) if degenerate or not planar. */
icg_status icg_polygon_add(icg_scene *s, const float (*pts)[3], int n, int material,
                           icg_error *err);

/* Radiance's binary files (radfiles.c): a mesh's .rtm and an instance's
 * frozen octree, added under xf; `material` is the primitive's modifier,
 * -1 for void (the file's own materials, in a name space of their own). */
icg_status icg_rtm_mesh_load(icg_scene *s, const char *path, const icg_xform *xf, int material, icg_error *err);
icg_status icg_instance_load(icg_scene *s, const char *path, const icg_xform *xf, const char *modifier,
                             icg_error *err);

/* Reads a mesh file with assimp into triangles; material < 0 uses the mesh's
 * own diffuse colours as plastic materials. */
icg_status icg_mesh_load(icg_scene *s, const char *path, const icg_xform *xf, int material,
                         icg_error *err);

#define ICG_SCENE_READ_MIN 4096 /* bytes a file read costs at least against --max-scene-bytes */
#define ICG_SCENE_MAX_DEPTH 32   /* nesting of !xform includes */

/* Counts bytes a scene load reads (a file, a generator's or a program's
 * output) against its cap, --max-scene-bytes; `origin` names them. */
icg_status icg_scene_charge_bytes(icg_scene *s, uint64_t bytes, const char *origin, icg_error *err);

/* A file a scene names (data, picture, font, .cal, mesh, octree): next to
 * the scene file (dir), else in each folder of RAYPATH, as Radiance looks. */
icg_status icg_scene_find_file(const char *dir, const char *name, char *out, size_t size, icg_error *err);

/* Adds a file's bytes to the scene hash: every file a render depends on
 * (data, pictures, fonts, .cal files, meshes, octrees) is in it, so a cache
 * file made before one of them changed is refused. */
icg_status icg_scene_hash_file(icg_scene *s, const char *path, const char *what, icg_error *err);

/* Reads a whole file and adds its bytes to the scene hash, refusing what is
 * not a regular file (`what` names what it should be: "scene file") and
 * what would pass the scene's byte cap. */
icg_status icg_scene_read_file(icg_scene *s, const char *path, const char *what, char **text, size_t *len,
                               icg_error *err);

/* Whether a Radiance type is a surface (polygon, sphere, ..., mesh, instance,
 * source) rather than a modifier. */
bool icg_surface_type(const char *type);

/* Adds one parsed primitive; `file`, `line` locate it for messages and `dir`
 * is where its relative file names (meshes) are resolved. */
icg_status icg_primitive_add(icg_scene *s, const char *modifier, const char *type, const char *name,
                             int nstr, const char *const *strs, int nint, int nreal,
                             const double *reals, const char *file, int line, const char *dir,
                             const icg_xform *xf, icg_error *err);

/* Runs an inline command (`!xform ...`, `!genbox ... | xform ...`; the text
 * after '!') as a pipeline of built-ins (commands.c), or of programs run
 * without a shell when the scene allows commands. */
icg_status icg_command_run(icg_scene *s, const char *cmd, const char *file, int line,
                           const char *dir, const icg_xform *xf, int depth, icg_error *err);

/* An inline command split into the words of each stage of its pipeline
 * (command_words.c). The words point into the buffer given to
 * icg_command_split, which they overwrite. */
#define ICG_COMMAND_MAX_WORDS 256
#define ICG_COMMAND_MAX_STAGES 16
typedef struct {
    char *words[ICG_COMMAND_MAX_WORDS + 1]; /* NULL after the last, for exec */
    int word_count;
} icg_command_stage;
typedef struct {
    icg_command_stage stages[ICG_COMMAND_MAX_STAGES];
    int stage_count;
} icg_command;
/* `where` ("scene.rad:12") prefixes the messages. */
icg_status icg_command_split(char *buf, icg_command *cmd, const char *where, icg_error *err);

/* Runs argv[0] (found on PATH) with the words of argv, no shell, in folder
 * `dir`, and returns what it printed (NUL-terminated, for the caller to
 * free); fails if it cannot start, exits non-zero or prints more than
 * max_bytes (command_exec.c). */
icg_status icg_command_capture(char *const *argv, const char *dir, size_t max_bytes, char **text, size_t *len,
                               icg_error *err);

/* Parses scene text held in memory (a generator's or a program's output);
 * `origin` names it in messages and `dir` resolves its relative names. */
icg_status icg_parse_buffer(icg_scene *s, const char *text, size_t len, const char *origin, const char *dir,
                            const icg_xform *xf, int depth, icg_error *err);

/* Parses one Radiance file (recursively through !xform) into the scene. */
icg_status icg_parse_file(icg_scene *s, const char *path, const icg_xform *xf, int depth,
                          icg_error *err);

/* Embree BVH and the light table, after everything is added. */
icg_status icg_scene_build(icg_scene *s, icg_error *err);
/* The light table (light_table.c): every sampled emitter, rectangles merged. */
icg_status icg_scene_build_lights(icg_scene *s, icg_error *err);
/* Unit geometric normal (right-hand rule) and area of triangle t; area may be NULL. */
void icg_triangle_geometry(const icg_scene *s, size_t t, float n[3], float *area);

/* Embree geometry of g's triangles (vertex buffer padded as Embree needs),
 * attached to rtc; nothing when g has none (id: RTC_INVALID_GEOMETRY_ID). */
icg_status icg_triangles_attach(RTCDevice device, icg_scene *g, RTCScene rtc, unsigned *id, icg_error *err);
/* The hit's normals, (u, v), flat, material and light from triangle prim of
 * g at barycentrics u, v, in g's coordinates. */
void icg_triangle_fill_hit(const icg_scene *g, unsigned prim, float u, float v, icg_hit *hit);

/* Shared geometry (instances.c). icg_prototype_find gives the prototype of
 * a file read with or without its own materials, or -1; icg_prototype_add
 * makes an empty one (fill its geometry, then icg_prototype_mark_slots, which
 * notes the slots its triangles use and its bounds). */
int icg_prototype_find(const icg_scene *s, const char *path, bool own_materials);
icg_status icg_prototype_add(icg_scene *s, const char *path, bool own_materials, int slot_count, int *index,
                             icg_error *err);
void icg_prototype_mark_slots(icg_prototype *p);
/* Whether a placement with these slot materials can share the prototype:
 * not when a slot it uses is an emitter or a mirror (the light table and the
 * virtual sources need those in world space: they are copied instead). */
bool icg_prototype_can_place(const icg_scene *s, const icg_prototype *p, const int *material);
/* Places a prototype; takes `material` (slot -> material, malloc'd) in every case. */
icg_status icg_instance_add(icg_scene *s, int prototype, const icg_xform *xf, int *material, icg_error *err);
void icg_instances_bounds(icg_scene *s);          /* grows the scene's bounds by every placement */
icg_status icg_instances_attach(icg_scene *s, icg_error *err); /* their BVHs and Embree instances */
void icg_instance_fill_hit(const icg_scene *s, unsigned inst_geom, unsigned prim, float u, float v, icg_hit *hit);
size_t icg_instances_triangle_count(const icg_scene *s);  /* triangles placed, each placement counted */
size_t icg_prototypes_triangle_count(const icg_scene *s); /* triangles stored for them */
void icg_instances_free(icg_scene *s);

/* Quadric intersection and area sampling (quadric.c). */
void icg_quadric_attach(icg_scene *s, RTCGeometry geom);
float icg_quadric_area(const icg_quadric *q);
void icg_quadric_sample(const icg_quadric *q, float u1, float u2, float pos[3], float normal[3]);
void icg_quadric_normal(const icg_quadric *q, const float pos[3], float normal[3]);
void icg_quadric_bounds(const icg_quadric *q, float lo[3], float hi[3]);

/* Transforms. icg_xform_parse reads xform's transform options (-t x y z,
 * -s f, -rx/-ry/-rz deg, -mx/-my/-mz, and -i N repeating the options since
 * the previous -i N times) from args, composing them after `parent`. When
 * first_file is given, parsing stops at the first non-option and stores its
 * index there; otherwise every argument must be an option. */
icg_status icg_xform_parse(const char *const *args, int n, const icg_xform *parent,
                           icg_xform *out, int *first_file, icg_error *err);
void icg_xform_identity(icg_xform *xf);
void icg_xform_point(const icg_xform *xf, const float in[3], float out[3]);
void icg_xform_vector(const icg_xform *xf, const float in[3], float out[3]); /* no translation */

#endif
