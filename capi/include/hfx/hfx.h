/* The hfx C API (libhfx.so): parse HyperFun models, evaluate their objects, and every host
 * operation of the hfx command — bounds, slices, OpenVDB bakes, meshes, painting, POV-Ray
 * includes (see "host operations" below) — with progress reports and cancellation.
 *
 * Plain C (C99), usable from ctypes (python/hfx is a package over it). No exception crosses
 * it; every function is safe to call with NULL handles (it then returns 0, NULL, -1 or
 * HFX_INVALID). Strings returned by the API are owned by the handle they come from and live
 * until it is freed.
 *
 * Threads: a program handle is immutable once made and may be shared; an evaluator may be
 * used by several threads at once (hfx_eval, hfx_eval_batch and the host operations are
 * thread-safe). Host operations run on thread pools of their own (hfx_run.threads), so the
 * caller's other threads are not limited. */
#ifndef HFX_HFX_H
#define HFX_HFX_H

#include <stddef.h>
#include <stdint.h>

/* Exported by libhfx itself (built with HFX_BUILDING_LIBRARY), imported by its users. */
#if defined(_WIN32)
#if defined(HFX_BUILDING_LIBRARY)
#define HFX_API __declspec(dllexport)
#else
#define HFX_API __declspec(dllimport)
#endif
#elif defined(HFX_BUILDING_LIBRARY)
#define HFX_API __attribute__((visibility("default")))
#else
#define HFX_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

typedef struct hfx_program hfx_program;
typedef struct hfx_evaluator hfx_evaluator;

/* Severity of a diagnostic. */
enum { HFX_ERROR = 0, HFX_WARNING = 1, HFX_NOTE = 2 };

/* ---- version ---- */
HFX_API const char* hfx_version_string(void); /* "0.1.0" */
HFX_API int hfx_version_major(void);
HFX_API int hfx_version_minor(void);
HFX_API int hfx_version_patch(void);

/* ---- programs ---- */
/* Parses `len` bytes of `text` (need not be NUL-terminated; may contain NULs). `name` is
 * the file name used in messages (NULL: "<text>"). Always returns a handle (NULL only when
 * out of memory); check hfx_program_ok(). */
HFX_API hfx_program* hfx_parse_text(const char* name, const char* text, size_t len);
/* As hfx_parse_text for a NUL-terminated string. */
HFX_API hfx_program* hfx_parse(const char* name, const char* text);
/* Reads and parses a file; a file that cannot be read gives a handle holding an error, and
 * so do a directory and a file or stream larger than 64 MiB (the input-size limit). */
HFX_API hfx_program* hfx_parse_file(const char* path);
/* The same with another input-size limit (bytes). */
HFX_API hfx_program* hfx_parse_file_max(const char* path, size_t max_bytes);
HFX_API void hfx_program_free(hfx_program* program);

/* 1 when the program parsed and checked without errors, else 0. */
HFX_API int hfx_program_ok(const hfx_program* program);

/* Diagnostics (errors and warnings), also when parsing failed. */
HFX_API int hfx_program_diag_count(const hfx_program* program);
HFX_API int hfx_program_error_count(const hfx_program* program);
/* "file:line:col: error: message", the source line, a caret, an optional hint; ends with
 * a newline. */
HFX_API const char* hfx_program_diag_text(const hfx_program* program, int i);
HFX_API const char* hfx_program_diag_message(const hfx_program* program, int i); /* message only */
HFX_API int hfx_program_diag_severity(const hfx_program* program, int i);        /* HFX_ERROR... */
HFX_API int hfx_program_diag_line(const hfx_program* program, int i);            /* 1-based, 0 = unknown */
HFX_API int hfx_program_diag_col(const hfx_program* program, int i);
/* All diagnostics' texts concatenated ("" when none). */
HFX_API const char* hfx_program_diagnostics(const hfx_program* program);

/* Objects (none when the program failed). Index 0 .. count-1. */
HFX_API int hfx_program_object_count(const hfx_program* program);
HFX_API const char* hfx_program_object_name(const hfx_program* program, int i);
HFX_API int hfx_program_object_x_dim(const hfx_program* program, int i);
HFX_API int hfx_program_object_a_dim(const hfx_program* program, int i);
HFX_API int hfx_program_object_s_dim(const hfx_program* program, int i); /* 0: no s[] */
/* `my_model` if present, else 0; -1 when there are no objects. */
HFX_API int hfx_program_default_object(const hfx_program* program);
/* Case-insensitive lookup; -1 if absent. */
HFX_API int hfx_program_find_object(const hfx_program* program, const char* name);

/* ---- evaluators ---- */
/* Compiles object `object` for the parameters a[0..a_count-1] (a_count may be less than
 * the object's a_dim: missing values are 0; more is an error). s_init (may be NULL, s_count
 * <= s_dim) gives the values s[] starts with at every point (missing: 0). Returns NULL on
 * failure and, when `error` is not NULL, writes a NUL-terminated message (truncated to
 * error_size bytes). The evaluator keeps what it needs: the program may be freed after. */
HFX_API hfx_evaluator* hfx_evaluator_new(const hfx_program* program, int object, const double* a, int a_count,
                                         const double* s_init, int s_count, char* error, size_t error_size);
/* The limits of compiling and evaluating (docs/robustness.md): the while-loop trips of one
 * point (all loops together), the steps of compiling and the instructions of the tape.
 * hfx_compile_limits_init sets the defaults (10,000,000; 5,000,000; 1,000,000). */
typedef struct hfx_compile_limits {
  size_t size;
  uint64_t loop_limit;
  uint64_t max_compile_work;
  uint64_t max_tape_size;
} hfx_compile_limits;
HFX_API void hfx_compile_limits_init(hfx_compile_limits* limits);
/* hfx_evaluator_new with other limits (NULL: the defaults). */
HFX_API hfx_evaluator* hfx_evaluator_new_limited(const hfx_program* program, int object, const double* a, int a_count,
                                                 const double* s_init, int s_count, const hfx_compile_limits* limits,
                                                 char* error, size_t error_size);
/* The general form: hfx_evaluator_new with the object's Lab / OkLab functions (hfA_RGBToLab,
 * hfA_Mix(..., "Lab"), ...) reading the model's colours as authored in `colorspace` (NULL: the
 * model's `-- colorspace:` line, else sRGB) of the OCIO config `ocio_config` (NULL: $OCIO, else
 * the bundled hfx.ocio; a space the config lacks is an error listing its spaces, docs/color.md)
 * and the limits `limits` (NULL: the defaults). Host operations given another colorspace or
 * ocio_config compile the object again for it. */
HFX_API hfx_evaluator* hfx_evaluator_new_in(const hfx_program* program, int object, const double* a, int a_count,
                                            const double* s_init, int s_count, const char* ocio_config,
                                            const char* colorspace, const hfx_compile_limits* limits, char* error,
                                            size_t error_size);
HFX_API void hfx_evaluator_free(hfx_evaluator* evaluator);

HFX_API int hfx_evaluator_x_dim(const hfx_evaluator* evaluator);
HFX_API int hfx_evaluator_a_dim(const hfx_evaluator* evaluator);
HFX_API int hfx_evaluator_s_dim(const hfx_evaluator* evaluator);
HFX_API const char* hfx_evaluator_object_name(const hfx_evaluator* evaluator);
/* Number of instructions of the compiled tape. */
HFX_API size_t hfx_evaluator_tape_size(const hfx_evaluator* evaluator);

/* One point: x[x_dim] -> *f and s[s_dim] (s may be NULL). Returns 1 on success; 0 on a
 * runtime error (f and s set to 0, the message with its model location written to `error`
 * when not NULL); -1 for invalid arguments. */
HFX_API int hfx_eval(hfx_evaluator* evaluator, const double* x, double* f, double* s, char* error,
                     size_t error_size);

/* n points packed as x[n * x_dim] -> f[n], s[n * s_dim] (s may be NULL), errors[n] (may
 * be NULL): 1 where the point had a runtime error (its f and s are then 0), else 0.
 * Returns the number of points with errors, or -1 for invalid arguments. Evaluated by the
 * batch (SIMD) evaluator in double precision: the same values as hfx_eval, bit for bit. */
HFX_API long hfx_eval_batch(hfx_evaluator* evaluator, size_t n, const double* x, double* f, double* s,
                            uint8_t* errors);

/* ==== host operations =====================================================================
 * What the hfx command does, for any host: bounds, slices, POV-Ray includes (and, as they
 * land, VDB bakes, meshes and painting). Each takes an evaluator (a compiled object), an
 * options struct and an hfx_run, and returns an HFX_* status:
 *
 *   hfx_slice_options o;  hfx_slice_options_init(&o);   // defaults, o.size = sizeof o
 *   o.width = o.height = 256;  o.u0 = o.v0 = -1.5;  o.u1 = o.v1 = 1.5;
 *   char msg[512];
 *   hfx_run run;  hfx_run_init(&run);  run.error = msg;  run.error_size = sizeof msg;
 *   float* f = malloc(256 * 256 * sizeof(float));
 *   if (hfx_slice(ev, &o, f, NULL, NULL, &run) != HFX_OK) puts(msg);
 *
 * Options structs begin with their size (set by the _init functions): a later version of
 * the library adds fields at the end and reads only the fields a caller's size covers. */

/* The version of this API (the structs and functions below): 2 for this header (1 without
 * hfx_farm_slurm). */
#define HFX_API_VERSION 2
HFX_API int hfx_api_version(void);

/* Statuses of host operations. */
enum {
  HFX_OK = 0,        /* done */
  HFX_FAILED = 1,    /* the model or the request is at fault: run->error says what and how to fix it
                        (file:line:col where the model is at fault); nothing was written */
  HFX_CANCELLED = 2, /* the cancel flag was set or the progress callback returned nonzero;
                        nothing was written and an old output file is intact */
  HFX_INVALID = 3    /* invalid arguments (NULL pointers, wrong sizes); run->error says which */
};

/* A cancel flag another thread (a UI, a signal handler) can set. */
typedef struct hfx_cancel hfx_cancel;
HFX_API hfx_cancel* hfx_cancel_new(void);
HFX_API void hfx_cancel_free(hfx_cancel* cancel);
HFX_API void hfx_cancel_set(hfx_cancel* cancel); /* thread-safe and async-signal-safe */
HFX_API void hfx_cancel_reset(hfx_cancel* cancel);
HFX_API int hfx_cancel_is_set(const hfx_cancel* cancel);

/* Progress: the fraction done in [0, 1] and the stage ("bounds", "sampling", "writing" ...).
 * Called from any thread, one call at a time; return nonzero to cancel the operation. */
typedef int (*hfx_progress_fn)(void* user, double fraction, const char* stage);

/* What every host operation takes besides its own options (all optional but size). */
typedef struct hfx_run {
  size_t size;              /* sizeof(hfx_run) (hfx_run_init) */
  hfx_progress_fn progress; /* NULL: no reports */
  void* progress_user;
  hfx_cancel* cancel;       /* NULL: only the progress callback can cancel */
  int threads;              /* threads of the operation's own pool; 0: all cores */
  char* error;              /* the message when the status is not HFX_OK (NUL-terminated, */
  size_t error_size;        /* truncated to error_size bytes); may be NULL */
  double timeout;           /* seconds the operation may take (0: no limit); past it the
                               operation stops with HFX_FAILED and a message saying so, and
                               writes nothing */
} hfx_run;
HFX_API void hfx_run_init(hfx_run* run);

/* ---- bounds ---- */
enum { HFX_BOUNDS_FOUND = 0, HFX_BOUNDS_EMPTY = 1, HFX_BOUNDS_UNBOUNDED = 2 };
typedef struct hfx_bounds_options {
  size_t size;
  const double* at; /* every coordinate's value (x[4..] of a 4-D model); x[1..3] ignored */
  int at_count;     /* values in `at` (missing: 0) */
  double search_lo[3], search_hi[3]; /* the search box (default [-1000, 1000]^3) */
} hfx_bounds_options;
HFX_API void hfx_bounds_options_init(hfx_bounds_options* options);
/* The box around every point where F >= 0 (interval culling): lo[3], hi[3] and *found
 * (HFX_BOUNDS_*: an empty object or one that reaches the search box is not a failure). */
HFX_API int hfx_bounds(hfx_evaluator* evaluator, const hfx_bounds_options* options, double lo[3], double hi[3],
                       int* found, const hfx_run* run);

/* ---- slices ---- */
typedef struct hfx_slice_options {
  size_t size;
  int width, height;            /* pixels (default 256 x 256) */
  double u0, u1, v0, v1;        /* pixel centres span [u0, u1] x [v0, v1] (default -1..1) */
  int axis_u, axis_v;           /* 0-based coordinates along columns and rows (default 0, 1) */
  const double* at;             /* every coordinate's value (the u and v entries ignored) */
  int at_count;
  int attributes;               /* nonzero: compute s[] at inside pixels */
} hfx_slice_options;
HFX_API void hfx_slice_options_init(hfx_slice_options* options);
/* F of a 2-D slice into the caller's buffers, row 0 at the top (largest v): f[width * height];
 * s[width * height * s_dim] (may be NULL; filled when options->attributes, zeros outside and
 * at errors); errors[width * height] (may be NULL): 1 where a runtime error stopped the
 * pixel. Returns HFX_OK even when pixels had runtime errors (counted in *error_count, may be
 * NULL; the first one's message, with its model location, in run->error). */
HFX_API int hfx_slice(hfx_evaluator* evaluator, const hfx_slice_options* options, float* f, float* s,
                      uint8_t* errors, long* error_count, const hfx_run* run);

/* ---- POV-Ray includes ---- */
enum { HFX_POV_AUTO = 0, HFX_POV_SDL = 1, HFX_POV_DF3 = 2 };
typedef struct hfx_pov_options {
  size_t size;
  const char* prefix;       /* NULL or "": from the file name */
  int mode;                 /* HFX_POV_AUTO (default), HFX_POV_SDL, HFX_POV_DF3 */
  int has_box;              /* nonzero: box[] is the contained_by box; else found */
  double box[6];            /* x0, y0, z0, x1, y1, z1 */
  int color[3];             /* 0-based s[] of r, g, b; -1: s1..s3 when the object has three
                               attributes or more (default), -2: no colour */
  int opacity;              /* 0-based s[] of the opacity (transmit); -1: none */
  const char* colorspace;   /* the model's colour space; NULL: its `-- colorspace:` line, else sRGB */
  const char* ocio_config;  /* NULL: $OCIO, else the bundled hfx.ocio */
  const double* at;         /* values of x[1..at_count]; x[4..at_count] are fixed at them */
  int at_count;
  int df3_res;              /* df3 points along the box's longest side (default 128) */
  int gradient_res;         /* max_gradient grid (default 128) */
} hfx_pov_options;
HFX_API void hfx_pov_options_init(hfx_pov_options* options);
typedef struct hfx_pov_result {
  size_t size;              /* sizeof(hfx_pov_result), set by the caller (or 0: not filled) */
  int mode;                 /* HFX_POV_SDL or HFX_POV_DF3 */
  int files;                /* files written (the include and its df3 files) */
  double max_gradient, band;
  double box[6];            /* the contained_by box */
  long errors;              /* df3: grid points with runtime errors */
  char note[512];           /* why auto chose df3, the colour conversion (one line each) */
} hfx_pov_result;
/* Writes the include at `path` (atomically; df3 files beside it). `result` may be NULL. */
HFX_API int hfx_pov_include(hfx_evaluator* evaluator, const char* path, const hfx_pov_options* options,
                            hfx_pov_result* result, const hfx_run* run);

/* ---- OpenVDB bakes ---- */
typedef struct hfx_vdb_options {
  size_t size;
  int res;                  /* voxels along the box's longest side (default 128) */
  double voxel_size;        /* > 0: the spacing in model units instead of res */
  int has_box;              /* nonzero: box[] (grown by band + 1 voxels); else found over every frame */
  double box[6];            /* x0, y0, z0, x1, y1, z1 */
  int band;                 /* the level set's half width in voxels (default 3) */
  const char* grids;        /* comma-separated names of the grids to write; NULL: surface, density
                               and every map */
  const char* maps;         /* attribute grids "name=s1,s2,s3;name2=s4" (1-based s[]; three make a
                               Vec3f grid); NULL: "color" from s1..s3 when the object has three
                               attributes or more; "": none */
  const char* color_name;   /* the colour grid's name; NULL: "color" ("Cd" for Houdini) */
  const char* colorspace;   /* the model's colours' space; NULL: its `-- colorspace:` line, else sRGB */
  const char* target_colorspace; /* the space written; NULL: lin_rec709 ("Linear" in Blender's config) */
  const char* ocio_config;  /* NULL: $OCIO, else the bundled hfx.ocio */
  int half;                 /* nonzero: float grids as 16-bit halves */
  const double* at;         /* values of x[1..at_count]; x[4..at_count] are fixed at them */
  int at_count;
  int has_frames;           /* nonzero: a sequence, frames first..last with x[4] from t0 to t1; the
                               path's run of '#' (else ".####" before the extension) is the frame */
  int frame_first, frame_last;
  double t0, t1;
  int tile_index, tile_count; /* tile_count > 1: only region tile tile_index (1-based) of that many,
                               a partial file per frame (".tileIofN" before the extension) that
                               hfx_merge_vdb_tiles joins exactly; 0 or 1: the whole grid */
  int resume;               /* nonzero: keep each file that exists and carries this bake's
                               hfx_bake_id (a killed sequence goes on; docs/robustness.md) */
  int no_space_check;       /* nonzero: write even when a file's estimate exceeds the free space
                               (a full disk is still HFX_FAILED, the old file kept) */
  double max_memory;        /* bytes the bake's estimated memory may take; 0: 80% of the machine's */
} hfx_vdb_options;
HFX_API void hfx_vdb_options_init(hfx_vdb_options* options);
typedef struct hfx_vdb_result {
  size_t size;              /* sizeof(hfx_vdb_result), set by the caller */
  int files;                /* files written (frames) */
  double box[6];            /* the box baked */
  double voxel_size;
  int points[3];            /* grid points per axis */
  long surface_voxels;      /* active voxels of the (last) level set */
  long errors;              /* points with runtime errors (all frames) */
  int kept;                 /* resume: files kept as they were */
} hfx_vdb_result;
/* Bakes the object into `path` (atomically; a cancelled or failed frame leaves no file and
 * its old file intact; frames finished before a cancel stay written). `result` may be NULL. */
HFX_API int hfx_bake_vdb(hfx_evaluator* evaluator, const char* path, const hfx_vdb_options* options,
                         hfx_vdb_result* result, const hfx_run* run);

/* Joins every tile 1..N of one bake (hfx_vdb_options.tile_*) into `output`: the one-piece
 * bake, voxel for voxel. Parts of different bakes, duplicates or missing tiles: HFX_FAILED
 * naming them. */
HFX_API int hfx_merge_vdb_tiles(const char* const* parts, int part_count, const char* output, const hfx_run* run);

/* ---- farm bakes on Slurm ---- */
/* A bake as hfx_bake_vdb describes it (its tile fields ignored), run on a Slurm cluster as
 * `hfx farm slurm` runs it (docs/farm.md): every frame and tile an item, a job array of
 * `per_task` items per task, a dependent merge array joining each frame's tiles. The whole
 * request is checked first (the model, object, a[], grids, maps, colour spaces, bounds, the
 * tiles against the grid); the bounds are found once over every frame. Then the call waits
 * until every task COMPLETED (HFX_OK), or fails (HFX_FAILED) naming each task that ended
 * otherwise with its node and log, or the deadline; a cancel (hfx_run) scancels the jobs
 * (HFX_CANCELLED). Progress: the fraction of tasks ended, stage "farm". The files must be on
 * a filesystem every node sees; a model parsed from text (or edited since) is frozen into
 * the work folder as model.hf for the tasks. */
typedef struct hfx_farm_options {
  size_t size;
  const char* hfx_binary;   /* the hfx the tasks run; NULL: $HFX_BINARY, else PREFIX/bin/hfx
                               beside this library, else `hfx` on PATH */
  int tiles;                /* region tiles per frame (default 1: no merge) */
  int per_task;             /* items per array task (default 1) */
  const char* workdir;      /* scripts, logs and tiles; NULL: OUTPUT_STEM.farm beside the output */
  const char* partition;    /* NULL: the site's default */
  const char* account;
  const char* job_name;     /* NULL: "hfx" */
  int cpus_per_task;        /* default 1; the tasks' threads */
  int merge_cpus;           /* the merge tasks' CPUs; 0: cpus_per_task */
  double deadline_seconds;  /* default 86400 */
  int resume;               /* nonzero: submit only the items and merges whose files are missing */
  int dry_run;              /* nonzero: write the scripts, submit nothing */
} hfx_farm_options;
HFX_API void hfx_farm_options_init(hfx_farm_options* options);
typedef struct hfx_farm_result {
  size_t size;              /* sizeof(hfx_farm_result), set by the caller */
  char bake_job[32];        /* the job ids ("" when that array was not needed) */
  char merge_job[32];
  int items, tasks, merges; /* submitted (with resume: what was missing) */
  int nothing_to_do;        /* resume: every file was there */
  double seconds;           /* submission to the last task's end */
  double box[6];            /* the box every task baked */
  char bake_script[1024];   /* the scripts' paths ("" when not needed) */
  char merge_script[1024];
} hfx_farm_result;
HFX_API int hfx_farm_slurm(hfx_evaluator* evaluator, const char* path, const hfx_vdb_options* vdb,
                           const hfx_farm_options* options, hfx_farm_result* result, const hfx_run* run);

/* ---- meshes ---- */
/* A mesh made by hfx: arrays owned by the handle, valid until hfx_mesh_free. */
typedef struct hfx_mesh hfx_mesh;
typedef struct hfx_mesh_options {
  size_t size;
  int res;                  /* voxels along the box's longest side (default 128) */
  double voxel_size;        /* > 0: the spacing instead of res */
  int has_box;              /* nonzero: box[]; else the object's bounds found by interval culling */
  double box[6];
  double adaptivity;        /* 0 (default): every voxel's polygon; up to 1: flat parts merged */
  int project;              /* nonzero (default): vertices moved onto F = 0 */
  int color[3];             /* 0-based s[] of r, g, b; -1 (default): s1..s3 when the object has three
                               attributes or more; -2: no colour */
  int opacity;              /* 0-based s[] of the alpha channel; -1: none */
  const char* colorspace;   /* the model's colours' space; NULL: its `-- colorspace:` line, else sRGB */
  const char* target_colorspace; /* the colours' space in the result; NULL: sRGB (what viewers expect) */
  const char* ocio_config;  /* NULL: $OCIO, else the bundled hfx.ocio */
  int float_colors;         /* PLY files: float colours instead of bytes */
  const double* at;         /* values of x[1..at_count] (x[4..] of a 4-D model) */
  int at_count;
  int no_space_check;       /* nonzero: write even when the file's estimate exceeds the free space */
  double max_memory;        /* bytes the mesh's estimated memory may take; 0: 80% of the machine's */
} hfx_mesh_options;
HFX_API void hfx_mesh_options_init(hfx_mesh_options* options);
/* Polygonises the object's surface, moves the vertices onto it and colours them: written to
 * `path` (.ply or .obj, atomically) when path is not NULL or "", and handed back in *mesh
 * when mesh is not NULL (free it with hfx_mesh_free). */
HFX_API int hfx_make_mesh(hfx_evaluator* evaluator, const char* path, const hfx_mesh_options* options, hfx_mesh** mesh,
                          const hfx_run* run);
HFX_API void hfx_mesh_free(hfx_mesh* mesh);
HFX_API size_t hfx_mesh_point_count(const hfx_mesh* mesh);
HFX_API const float* hfx_mesh_points(const hfx_mesh* mesh); /* x, y, z per point */
HFX_API size_t hfx_mesh_face_count(const hfx_mesh* mesh);
/* Face f has the vertices face_vertices[face_starts[f] .. face_starts[f + 1]) (quads, then
 * triangles), counter-clockwise seen from outside. */
HFX_API const uint32_t* hfx_mesh_face_starts(const hfx_mesh* mesh); /* face_count + 1 */
HFX_API const uint32_t* hfx_mesh_face_vertices(const hfx_mesh* mesh);
/* The faces as triangles (each polygon a fan from its first vertex), 3 indices each. */
HFX_API size_t hfx_mesh_triangle_count(const hfx_mesh* mesh);
HFX_API const uint32_t* hfx_mesh_triangles(const hfx_mesh* mesh);
HFX_API int hfx_mesh_color_channels(const hfx_mesh* mesh);  /* 0, 3 (RGB) or 4 (RGBA) */
HFX_API const float* hfx_mesh_colors(const hfx_mesh* mesh); /* channels per point, nominally 0..1 */

/* ---- painting ---- */
typedef struct hfx_paint_options {
  size_t size;
  int color[3];             /* as hfx_mesh_options (default s1..s3); painting needs a colour or an opacity */
  int opacity;
  const char* colorspace;
  const char* target_colorspace; /* NULL: sRGB */
  const char* ocio_config;
  const double* at;         /* values of x[1..at_count]; x[1..3] come from the points */
  int at_count;
  int has_transform;        /* nonzero: point p is evaluated at M p + t, transform = [M | t] row-major 3x4 */
  double transform[12];
  int float_colors;         /* PLY output: float colours */
} hfx_paint_options;
HFX_API void hfx_paint_options_init(hfx_paint_options* options);
/* The model's colour at n points (x, y, z each): colors[n * channels] (room for n * 4 floats),
 * *channels 3 or 4 (may be NULL); points with a runtime error get magenta and are counted in
 * *errors (may be NULL; the first one's message in run->error). */
HFX_API int hfx_paint_points(hfx_evaluator* evaluator, size_t n, const double* points, const hfx_paint_options* options,
                             float* colors, int* channels, long* errors, const hfx_run* run);
/* Colours the vertices of a mesh file (.ply, .obj, .off, .stl) and writes `output` (.ply or .obj). */
HFX_API int hfx_paint_file(hfx_evaluator* evaluator, const char* input, const char* output,
                           const hfx_paint_options* options, long* errors, const hfx_run* run);

#ifdef __cplusplus
}
#endif

#endif /* HFX_HFX_H */
