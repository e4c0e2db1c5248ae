/* The hfx C API: parse HyperFun models and evaluate their objects.
 *
 * Plain C (C99), usable from ctypes. No exception crosses it; every function is safe to
 * call with NULL handles (it then returns 0, NULL or -1). Strings returned by the API are
 * owned by the handle they come from and live until it is freed.
 *
 * Threads: a program handle is immutable once made and may be shared; an evaluator may be
 * used by several threads at once (hfx_eval and hfx_eval_batch are thread-safe). */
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
/* Reads and parses a file; a file that cannot be read gives a handle holding an error. */
HFX_API hfx_program* hfx_parse_file(const char* path);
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

#ifdef __cplusplus
}
#endif

#endif /* HFX_HFX_H */
