/* netsketch.h: the C interface (C99) to netsketch's following transfer, for engine plugins
 * (Unity, Godot, Unreal), other languages (Python's ctypes) and debug builds that link the
 * optimised library instead of compiling the templates with their own flags.
 *
 * Two opaque handles:
 *   netsketch_rig        built once, offline, from the example database and the target's sketch;
 *                        immutable: any number of performers in any threads may share it.
 *   netsketch_performer  one performer on a rig: their calibration, the solvers' warm starts,
 *                        the smoothing filters. One thread's at a time.
 * Points are interleaved float buffers, x then y per point (xy[2 i], xy[2 i + 1]), in pixels: the
 * performer's landmarks in the tracker's image, the outputs in the target sketch's own frame.
 * The landmark layout is iBUG 68.
 *
 * Set-up calls (build, create) allocate and may take seconds; they return a status and, when
 * `message` is not NULL, write a NUL-terminated explanation into it (truncated to
 * `message_size`, naming the file, option or argument at fault). The per-frame calls (step,
 * lost, recalibrate) never allocate and never block. No call throws or aborts; every call takes
 * NULL handles and returns NETSKETCH_NOT_INITIALIZED for them.
 *
 * Built as the libraries netsketch_c (static) and netsketch_c_shared (shared), optimised whatever
 * the including project's build type (docs/design.md, "C API"). */
#ifndef NETSKETCH_H
#define NETSKETCH_H

#include <stddef.h>

#if defined(_WIN32) && defined(NETSKETCH_C_SHARED)
#if defined(NETSKETCH_C_BUILDING)
#define NETSKETCH_C_EXPORT __declspec(dllexport)
#else
#define NETSKETCH_C_EXPORT __declspec(dllimport)
#endif
#elif defined(__GNUC__)
#define NETSKETCH_C_EXPORT __attribute__((visibility("default")))
#else
#define NETSKETCH_C_EXPORT
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* The interface's version: a program built against one version refuses a library of another
 * (compare netsketch_c_api_version() with NETSKETCH_C_API_VERSION at start-up). */
#define NETSKETCH_C_API_VERSION 2  /* 2: netsketch_rig_load, netsketch_rig_load_memory */

/* The values 0-10 are netsketch::Status's (status.hpp); the set-up calls add 100-103. */
typedef enum netsketch_status {
  NETSKETCH_OK = 0,
  NETSKETCH_NON_FINITE_INPUT = 1,      /* a NaN or an infinity in the input */
  NETSKETCH_SIZE_MISMATCH = 2,         /* a buffer's size differs from the rig's */
  NETSKETCH_NOT_POSITIVE_SEMIDEFINITE = 3,
  NETSKETCH_NOT_SYMMETRIC = 4,
  NETSKETCH_DEGENERATE_INPUT = 5,      /* coincident or collinear points, a zero scale */
  NETSKETCH_NOT_INITIALIZED = 6,       /* a NULL handle, or a call before the set-up succeeded */
  NETSKETCH_NOT_CONVERGED = 7,
  NETSKETCH_INVALID_PARAMETER = 8,     /* a setting outside its domain; a time not advancing */
  NETSKETCH_OVERFLOW = 9,
  NETSKETCH_IMPLAUSIBLE_HEAD_MOTION = 10,
  NETSKETCH_INVALID_ARGUMENT = 100,    /* set-up: a bad argument, or a --database source that does
                                          not exist or holds no pair (see the message) */
  NETSKETCH_IO_ERROR = 101,            /* set-up: a sketch or landmarks file, or a file of a
                                          database source, that cannot be opened, read or parsed */
  NETSKETCH_OUT_OF_MEMORY = 102,
  NETSKETCH_INTERNAL_ERROR = 103       /* a bug: please report the message */
} netsketch_status;

typedef struct netsketch_rig netsketch_rig;
typedef struct netsketch_performer netsketch_performer;

/* What a rig is built from: netsketch-animate's --database, --sketch, --landmarks, --k and
 * --lambda (`netsketch-animate --help`). Fill it with netsketch_rig_sources_default() first. */
typedef struct netsketch_rig_sources {
  /* The example database: `database_count` sources as netsketch-animate's --database takes them
   * (a directory of London pairs, "ICT_FILE,identities=N,seed=S", ...). */
  const char* const* database;
  size_t database_count;
  const char* sketch;     /* the target's sketch: a .tem (London) or an .svg */
  const char* landmarks;  /* the sketch's neutral feature points: a .pts of 68 points */
  /* Level 2's neighbours K (> 0) and lambda (>= 0), netsketch-animate's --k and --lambda; k 0
   * (and lambda 0): both chosen per component by cross-validation (its default, seconds more). */
  int k;
  double lambda;
} netsketch_rig_sources;

/* A performer's live settings (netsketch-animate's --smoothing and the lost-face timings). */
typedef struct netsketch_performer_settings {
  int smoothing;           /* 1: One Euro filters per face region (the default); 0: none */
  double hold_seconds;     /* a lost face: the last output held this long, then ... */
  double ease_seconds;     /* ... eased to the target's neutral over this long */
  double resume_seconds;   /* a returning face: from the shown output to the new one */
} netsketch_performer_settings;

/* A stroke of the sketch: `count` points from point `first` of the sketch buffer. */
typedef struct netsketch_stroke_range {
  long first;
  long count;
  int cubic_bezier;  /* 1: the points are a cubic Bezier chain (p0 c1 c2 p1 c1 c2 p2 ...); 0: a polyline */
  int closed;
  double width;      /* stroke width, in the sketch's pixels */
  int layer;         /* drawing order: lower layers first */
} netsketch_stroke_range;

/* Versions: of this interface (NETSKETCH_C_API_VERSION) and of the library ("0.1.0"). */
NETSKETCH_C_EXPORT int netsketch_c_api_version(void);
NETSKETCH_C_EXPORT const char* netsketch_version(void);
/* A status's stable name ("size_mismatch"); "unknown" for a value not listed above. */
NETSKETCH_C_EXPORT const char* netsketch_status_string(int status);

NETSKETCH_C_EXPORT netsketch_rig_sources netsketch_rig_sources_default(void);
NETSKETCH_C_EXPORT netsketch_performer_settings netsketch_performer_settings_default(void);

/* Offline: reads the sources and builds the rig (*rig stays NULL on error). */
NETSKETCH_C_EXPORT netsketch_status netsketch_rig_build(const netsketch_rig_sources* sources,
                                                        netsketch_rig** rig, char* message,
                                                        size_t message_size);
/* Loads a rig file netsketch-bake wrote (--method follow --levels 1,2,3 --deformation offset,
 * the composition this interface runs): no database files, no cross-validation, a few
 * milliseconds. A file that is not a rig, truncated, damaged, of another byte order or format
 * version, or baked for another composition is refused with NETSKETCH_INVALID_ARGUMENT (or
 * NETSKETCH_IO_ERROR when it cannot be opened) and a message naming the byte and what was
 * expected; *rig stays NULL then. */
NETSKETCH_C_EXPORT netsketch_status netsketch_rig_load(const char* path, netsketch_rig** rig,
                                                       char* message, size_t message_size);
/* The same from a rig file's bytes in memory (an engine's own asset or pack file); the bytes are
 * read during the call only. */
NETSKETCH_C_EXPORT netsketch_status netsketch_rig_load_memory(const void* bytes, size_t size, netsketch_rig** rig,
                                                              char* message, size_t message_size);
/* Releases the caller's reference; performers keep theirs. NULL is accepted. */
NETSKETCH_C_EXPORT void netsketch_rig_release(netsketch_rig* rig);

/* The buffers' sizes: landmarks (68), sketch points, strokes (0 for a NULL rig). */
NETSKETCH_C_EXPORT size_t netsketch_rig_landmark_count(const netsketch_rig* rig);
NETSKETCH_C_EXPORT size_t netsketch_rig_sketch_point_count(const netsketch_rig* rig);
NETSKETCH_C_EXPORT size_t netsketch_rig_stroke_count(const netsketch_rig* rig);
/* Writes min(capacity, stroke count) ranges; returns the stroke count. */
NETSKETCH_C_EXPORT size_t netsketch_rig_stroke_ranges(const netsketch_rig* rig,
                                                      netsketch_stroke_range* ranges,
                                                      size_t capacity);
/* The target at rest, its 68 feature points and its sketch points (what a performer's rest pose
 * animates to), into buffers of 2 x the counts above; NULL skips one. */
NETSKETCH_C_EXPORT netsketch_status netsketch_rig_neutral(const netsketch_rig* rig,
                                                          float* landmarks_xy, size_t landmarks,
                                                          float* sketch_xy, size_t sketch_points);

/* Offline: a performer on `rig`, calibrated on their rest pose `neutral_xy` (2 x landmarks
 * floats); `settings` NULL for the defaults. *performer stays NULL on error. */
NETSKETCH_C_EXPORT netsketch_status netsketch_performer_create(
    const netsketch_rig* rig, const float* neutral_xy, size_t landmarks,
    const netsketch_performer_settings* settings, netsketch_performer** performer, char* message,
    size_t message_size);
NETSKETCH_C_EXPORT void netsketch_performer_release(netsketch_performer* performer);

/* Per frame, at `time` seconds (increasing): the performer's landmarks to the animated target.
 * The outputs are written on every status but not_initialized, size_mismatch and
 * invalid_parameter: on a lost or refused frame (non-finite, implausible), the last good output
 * held, then eased to the neutral, as netsketch_performer_lost does. A NULL input or landmark
 * output, or a NULL sketch output with a sketch point count above 0, is size_mismatch. */
NETSKETCH_C_EXPORT netsketch_status netsketch_performer_step(
    netsketch_performer* performer, const float* landmarks_xy, size_t landmarks, double time,
    float* out_landmarks_xy, size_t out_landmarks, float* out_sketch_xy, size_t out_sketch_points);
/* The tracker lost the face at `time`: the held, then easing output. */
NETSKETCH_C_EXPORT netsketch_status netsketch_performer_lost(
    netsketch_performer* performer, double time, float* out_landmarks_xy, size_t out_landmarks,
    float* out_sketch_xy, size_t out_sketch_points);
/* Live calibration: the performer's rest pose replaced (a frame the performer marked); the
 * output blends to the new zero. Nothing changes on error. */
NETSKETCH_C_EXPORT netsketch_status netsketch_performer_recalibrate(netsketch_performer* performer,
                                                                    const float* rest_xy,
                                                                    size_t landmarks);

#ifdef __cplusplus
}
#endif

#endif /* NETSKETCH_H */
