/* A plain C99 program on the C interface, as an engine plugin uses it: a rig from the shipped
 * data, a performer on a shipped track, every frame stepped into the program's own float buffers.
 * Checks what the interface promises (include/netsketch.h) and exits 1 naming the first broken
 * promise:
 *   - the version, and the status names;
 *   - a missing file is an io_error whose message names it; bad arguments are refused, named;
 *   - the buffers' sizes, and the stroke ranges tiling the sketch's points;
 *   - the performer's rest pose animates to the target's neutral;
 *   - every frame steps, finite; the animated mouth opens where the performer's does;
 *   - a NaN frame is refused and the last output held; sizes, NULLs and time are checked;
 *   - no per-frame call allocates (malloc counted: counting_malloc.c);
 *   - a second performer on the same rig after the first rig handle is released.
 *
 *   c_program DATA_DIR TRACK_FILE */
#include <netsketch.h>

#include "track_text.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define LANDMARKS 68
#define MAX_FRAMES 2000

static int failures = 0;
extern size_t netsketch_test_allocations; /* counting_malloc.c */
extern const int netsketch_test_counting;

static void check(int ok, const char* what) {
  if (!ok) {
    fprintf(stderr, "c_program: FAILED: %s\n", what);
    ++failures;
  }
}

static double correlation(const double* a, const double* b, long n) {
  double ma = 0, mb = 0, sab = 0, saa = 0, sbb = 0;
  for (long i = 0; i < n; ++i) ma += a[i], mb += b[i];
  ma /= (double)n, mb /= (double)n;
  for (long i = 0; i < n; ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / sqrt(saa * sbb);
}

static float largest_difference(const float* a, const float* b, size_t n) {
  float d = 0;
  for (size_t i = 0; i < n; ++i) d = fmaxf(d, fabsf(a[i] - b[i]));
  return d;
}

static int all_finite(const float* a, size_t n) {
  for (size_t i = 0; i < n; ++i)
    if (!isfinite(a[i])) return 0;
  return 1;
}

/* A rig file netsketch-bake wrote from the same sources (K 10, lambda 0.1): refusals named,
   then a performer on the loaded rig steps exactly as one on the rig built from the files. */
static void check_baked_rig(const char* path, const char* data, const netsketch_rig* built, const float* frames,
                            long frame_count) {
  char message[512], pts[1024];
  snprintf(pts, sizeof pts, "%s/london/neutral/001.pts", data);
  netsketch_rig* loaded = (netsketch_rig*)&message; /* must be reset to NULL on error */
  netsketch_status s = netsketch_rig_load("no/such/file.rig", &loaded, message, sizeof message);
  check(s == NETSKETCH_IO_ERROR && loaded == NULL && strstr(message, "no/such/file.rig") != NULL,
        "a missing rig file is an io_error, named");
  s = netsketch_rig_load(pts, &loaded, message, sizeof message);
  check(s == NETSKETCH_INVALID_ARGUMENT && loaded == NULL && strstr(message, "not a rig file") != NULL,
        "a .pts file is not a rig file, said so");
  check(netsketch_rig_load(NULL, &loaded, message, sizeof message) == NETSKETCH_INVALID_ARGUMENT, "a NULL path refused");
  s = netsketch_rig_load(path, &loaded, message, sizeof message);
  if (s != NETSKETCH_OK) {
    fprintf(stderr, "c_program: netsketch_rig_load: %s: %s\n", netsketch_status_string(s), message);
    exit(1);
  }
  /* From memory, as an engine's asset system hands the bytes: the same rig; a byte short, refused. */
  FILE* file = fopen(path, "rb");
  check(file != NULL, "the rig file opens");
  fseek(file, 0, SEEK_END);
  const long bytes = ftell(file);
  fseek(file, 0, SEEK_SET);
  unsigned char* rig_bytes = malloc((size_t)bytes);
  check(fread(rig_bytes, 1, (size_t)bytes, file) == (size_t)bytes, "the rig file is read");
  fclose(file);
  netsketch_rig* from_memory = NULL;
  s = netsketch_rig_load_memory(rig_bytes, (size_t)bytes - 1, &from_memory, message, sizeof message);
  check(s == NETSKETCH_INVALID_ARGUMENT && from_memory == NULL && strstr(message, "truncated") != NULL,
        "a rig one byte short in memory is refused, said so");
  check(netsketch_rig_load_memory(NULL, 10, &from_memory, message, sizeof message) == NETSKETCH_INVALID_ARGUMENT,
        "NULL bytes refused");
  s = netsketch_rig_load_memory(rig_bytes, (size_t)bytes, &from_memory, message, sizeof message);
  free(rig_bytes); /* read during the call only */
  check(s == NETSKETCH_OK && from_memory != NULL, "the rig loads from memory");
  check(netsketch_rig_sketch_point_count(from_memory) == netsketch_rig_sketch_point_count(built) &&
        netsketch_rig_stroke_count(from_memory) == netsketch_rig_stroke_count(built), "... with the built rig's sizes");
  netsketch_rig_release(from_memory);

  const size_t n = netsketch_rig_landmark_count(built), m = netsketch_rig_sketch_point_count(built);
  check(netsketch_rig_landmark_count(loaded) == n && netsketch_rig_sketch_point_count(loaded) == m &&
        netsketch_rig_stroke_count(loaded) == netsketch_rig_stroke_count(built), "the loaded rig's sizes are the built one's");
  netsketch_performer_settings plain = netsketch_performer_settings_default();
  plain.smoothing = 0;
  netsketch_performer *a = NULL, *b = NULL;
  check(netsketch_performer_create(built, frames, n, &plain, &a, message, sizeof message) == NETSKETCH_OK &&
        netsketch_performer_create(loaded, frames, n, &plain, &b, message, sizeof message) == NETSKETCH_OK,
        "performers on both rigs");
  float* la = malloc(2 * n * sizeof(float));
  float* lb = malloc(2 * n * sizeof(float));
  float* pa = malloc(2 * m * sizeof(float));
  float* pb = malloc(2 * m * sizeof(float));
  long same = 0, stepped = 0;
  for (long f = 0; f < frame_count; ++f, ++stepped) {
    const float* frame = frames + f * 2 * LANDMARKS;
    const double t = (double)(f + 1) / 25.0;
    const netsketch_status sa = netsketch_performer_step(a, frame, n, t, la, n, pa, m);
    const netsketch_status sb = netsketch_performer_step(b, frame, n, t, lb, n, pb, m);
    same += sa == NETSKETCH_OK && sb == NETSKETCH_OK && memcmp(la, lb, 2 * n * sizeof(float)) == 0 && memcmp(pa, pb, 2 * m * sizeof(float)) == 0;
  }
  check(same == stepped && stepped == frame_count, "every frame steps to the same bits on the loaded and the built rig");
  printf("c_program: %s loaded: %ld of %ld frames identical to the rig built from the files\n", path, same, stepped);
  free(la), free(lb), free(pa), free(pb);
  netsketch_performer_release(a);
  netsketch_performer_release(b);
  netsketch_rig_release(loaded);
}

int main(int argc, char** argv) {
  if (argc != 3 && argc != 4) {
    fprintf(stderr, "usage: c_program DATA_DIR TRACK_FILE [RIG_FILE]\n");
    return 2;
  }
  const char* data = argv[1];
  static float frames[MAX_FRAMES * 2 * LANDMARKS];
  const long frame_count = read_track_text("c_program", argv[2], frames, MAX_FRAMES);
  /* Printed now: stdout's buffer is allocated at its first use, never inside a counted stretch. */
  printf("c_program: %s: %ld frames\n", argv[2], frame_count);
  char message[512], london[1024], ict[1024], sketch[1024], pts[1024], missing[1024];
  snprintf(london, sizeof london, "%s/london", data);
  snprintf(ict, sizeof ict, "%s/ict/ict_lm68.txt,identities=40,seed=1", data);
  snprintf(sketch, sizeof sketch, "%s/london/sketch/001.tem", data);
  snprintf(pts, sizeof pts, "%s/london/neutral/001.pts", data);
  snprintf(missing, sizeof missing, "%s/london/sketch/no_such_sketch.tem", data);
  const char* database[] = {london, ict};

  check(netsketch_c_api_version() == NETSKETCH_C_API_VERSION, "the library's interface version is this header's");
  check(strlen(netsketch_version()) > 0, "a version string");
  check(strcmp(netsketch_status_string(NETSKETCH_SIZE_MISMATCH), "size_mismatch") == 0, "status names");
  check(strcmp(netsketch_status_string(NETSKETCH_IO_ERROR), "io_error") == 0, "set-up status names");
  check(strcmp(netsketch_status_string(-5), "unknown") == 0, "an unknown status is named so");

  /* Errors: named, nothing built. */
  netsketch_rig_sources sources = netsketch_rig_sources_default();
  sources.database = database;
  sources.database_count = 2;
  sources.sketch = missing;
  sources.landmarks = pts;
  sources.k = 10;  /* fixed K and lambda: the rig builds in a second (0, 0: cross-validated) */
  sources.lambda = 0.1;
  netsketch_rig* rig = (netsketch_rig*)&sources; /* must be reset to NULL on error */
  netsketch_status s = netsketch_rig_build(&sources, &rig, message, sizeof message);
  check(s == NETSKETCH_IO_ERROR && rig == NULL, "a missing sketch file is an io_error, no rig");
  check(strstr(message, "no_such_sketch.tem") != NULL, "the message names the missing file");
  sources.sketch = sketch;
  sources.k = 0, sources.lambda = 0.1;
  s = netsketch_rig_build(&sources, &rig, message, sizeof message);
  check(s == NETSKETCH_INVALID_ARGUMENT && strstr(message, "lambda 0.1") != NULL, "lambda without k is refused, named");
  sources.k = -3;
  s = netsketch_rig_build(&sources, &rig, message, sizeof message);
  check(s == NETSKETCH_INVALID_ARGUMENT && strstr(message, "k -3") != NULL, "a negative k is refused, named");
  sources.k = 10;
  check(netsketch_rig_build(NULL, &rig, message, sizeof message) == NETSKETCH_INVALID_ARGUMENT, "NULL sources refused");

  sources.lambda = 0.1;
  s = netsketch_rig_build(&sources, &rig, message, sizeof message);
  if (s != NETSKETCH_OK) {
    fprintf(stderr, "c_program: netsketch_rig_build: %s: %s\n", netsketch_status_string(s), message);
    return 1;
  }

  if (argc == 4) check_baked_rig(argv[4 - 1], data, rig, frames, frame_count);

  /* Sizes and strokes. */
  const size_t n = netsketch_rig_landmark_count(rig), m = netsketch_rig_sketch_point_count(rig);
  check(n == LANDMARKS && m > 0, "68 landmarks and some sketch points");
  const size_t strokes = netsketch_rig_stroke_count(rig);
  netsketch_stroke_range* ranges = malloc(strokes * sizeof *ranges);
  check(netsketch_rig_stroke_ranges(rig, ranges, strokes) == strokes && strokes > 0, "the stroke ranges");
  long next = 0;
  for (size_t i = 0; i < strokes; ++i) {
    check(ranges[i].first == next && ranges[i].count > 0 && ranges[i].width > 0, "strokes follow each other");
    next = ranges[i].first + ranges[i].count;
  }
  check(next == (long)m, "the strokes cover every sketch point");

  float* neutral_landmarks = malloc(2 * n * sizeof(float));
  float* neutral_sketch = malloc(2 * m * sizeof(float));
  float* landmarks = malloc(2 * n * sizeof(float));
  float* points = malloc(2 * m * sizeof(float));
  float* held = malloc(2 * m * sizeof(float));
  check(netsketch_rig_neutral(rig, neutral_landmarks, n, neutral_sketch, m) == NETSKETCH_OK, "the rig's neutral");
  check(netsketch_rig_neutral(rig, neutral_landmarks, n - 1, NULL, 0) == NETSKETCH_SIZE_MISMATCH, "neutral: sizes checked");

  /* At rest: the performer's own rest pose animates to the target's neutral. */
  netsketch_performer_settings plain = netsketch_performer_settings_default();
  plain.smoothing = 0;
  netsketch_performer* performer = NULL;
  s = netsketch_performer_create(rig, frames, n - 1, &plain, &performer, message, sizeof message);
  check(s == NETSKETCH_INVALID_ARGUMENT && performer == NULL && strstr(message, "landmarks") != NULL,
        "a neutral of 67 points is refused, named");
  s = netsketch_performer_create(rig, frames, n, &plain, &performer, message, sizeof message);
  if (s != NETSKETCH_OK) {
    fprintf(stderr, "c_program: netsketch_performer_create: %s: %s\n", netsketch_status_string(s), message);
    return 1;
  }
  s = netsketch_performer_step(performer, frames, n, 0.0, landmarks, n, points, m);
  check(s == NETSKETCH_OK, "the rest frame steps");
  /* To rounding: the neutral goes through the canonical frame and back (a pixel is 1; 1e-3 is
     far below anything drawn, and far above float rounding at these coordinates). */
  check(largest_difference(landmarks, neutral_landmarks, 2 * n) < 1e-3f, "the rest pose gives the target's neutral landmarks");
  check(largest_difference(points, neutral_sketch, 2 * m) < 1e-3f, "the rest pose gives the target's neutral sketch");
  netsketch_performer_release(performer);

  /* The performance, smoothed (the default settings); the first rig handle released first: the
     performer keeps the rig. */
  performer = NULL;
  const size_t before_create = netsketch_test_allocations;
  s = netsketch_performer_create(rig, frames, n, NULL, &performer, message, sizeof message);
  check(s == NETSKETCH_OK, "a smoothed performer");
  /* The counting's positive control: creating a performer allocates (copies of the rig's parts). */
  check(!netsketch_test_counting || netsketch_test_allocations > before_create, "malloc is counted");
  netsketch_rig_release(rig);
  rig = NULL;
  double* source_mouth = malloc((size_t)frame_count * sizeof(double));
  double* target_mouth = malloc((size_t)frame_count * sizeof(double));
  long stepped = 0;
  const size_t allocations_before = netsketch_test_allocations;
  const clock_t started = clock();
  for (long f = 0; f < frame_count; ++f) {
    const float* frame = frames + f * 2 * LANDMARKS;
    s = netsketch_performer_step(performer, frame, n, (double)(f + 1) / 25.0, landmarks, n, points, m);
    if (s != NETSKETCH_OK) continue;
    if (!all_finite(landmarks, 2 * n) || !all_finite(points, 2 * m)) {
      check(0, "finite outputs");
      break;
    }
    source_mouth[stepped] = mouth_opening(frame);
    target_mouth[stepped] = mouth_opening(landmarks);
    ++stepped;
  }
  const double seconds = (double)(clock() - started) / CLOCKS_PER_SEC;
  const size_t track_allocations = netsketch_test_allocations - allocations_before;
  check(stepped == frame_count, "every frame of the track steps");
  const double r = correlation(source_mouth, target_mouth, stepped);
  /* Reported, not checked (timing belongs to the benchmarks): what a step costs in this build,
     e.g. a Debug program linking the optimised library (docs/benchmarks.md). */
  printf("c_program: %ld of %ld frames stepped, %.1f us of CPU per step; mouth opening correlation %.3f\n",
         stepped, frame_count, 1e6 * seconds / (double)frame_count, r);
  /* The following transfer reaches 0.9 and more on the shipped tracks (docs/results.md);
     0.5 fails any output that does not move with the performer (a neutral held, noise). */
  check(r > 0.5, "the animated mouth opens where the performer's does");

  /* A NaN frame: refused, the last output held (written again: the buffers are poisoned first). */
  memcpy(held, points, 2 * m * sizeof(float));
  float nan_frame[2 * LANDMARKS];
  memcpy(nan_frame, frames, sizeof nan_frame);
  nan_frame[10] = NAN;
  double t = (double)(frame_count + 1) / 25.0;
  for (size_t i = 0; i < 2 * m; ++i) points[i] = NAN;
  s = netsketch_performer_step(performer, nan_frame, n, t, landmarks, n, points, m);
  check(s == NETSKETCH_NON_FINITE_INPUT, "a NaN frame is refused");
  check(largest_difference(points, held, 2 * m) == 0.0f, "... and the last output written again, held");
  for (size_t i = 0; i < 2 * m; ++i) points[i] = NAN;
  s = netsketch_performer_lost(performer, t + 0.04, landmarks, n, points, m);
  check(s == NETSKETCH_OK && largest_difference(points, held, 2 * m) == 0.0f, "a lost face is held at first");
  /* After the hold (0.25 s) and the ease (0.5 s): the target's neutral. */
  s = netsketch_performer_lost(performer, t + 1.0, landmarks, n, points, m);
  check(s == NETSKETCH_OK && largest_difference(points, neutral_sketch, 2 * m) < 1e-3f &&
            largest_difference(landmarks, neutral_landmarks, 2 * n) < 1e-3f,
        "a face lost for a second has eased to the neutral");
  check(largest_difference(held, neutral_sketch, 2 * m) > 1.0f, "(the held frame was not the neutral)");

  /* Sizes, NULLs, time. */
  t += 1.0;
  check(netsketch_performer_step(performer, frames, n - 1, t + 1, landmarks, n, points, m) == NETSKETCH_SIZE_MISMATCH,
        "a frame of 67 points");
  check(netsketch_performer_step(performer, frames, n, t + 1, landmarks, n, points, m - 1) == NETSKETCH_SIZE_MISMATCH,
        "a sketch buffer too short");
  check(netsketch_performer_step(performer, frames, n, t + 1, NULL, n, points, m) == NETSKETCH_SIZE_MISMATCH,
        "a NULL output");
  check(netsketch_performer_step(NULL, frames, n, t + 1, landmarks, n, points, m) == NETSKETCH_NOT_INITIALIZED,
        "a NULL performer");
  check(netsketch_performer_step(performer, frames, n, 0.5, landmarks, n, points, m) == NETSKETCH_INVALID_PARAMETER,
        "time must advance");
  check(netsketch_performer_recalibrate(performer, frames + 2 * LANDMARKS, n) == NETSKETCH_OK, "live recalibration");
  check(netsketch_performer_recalibrate(performer, nan_frame, n) == NETSKETCH_NON_FINITE_INPUT,
        "a NaN rest pose is refused");
  const size_t other_allocations = netsketch_test_allocations - allocations_before - track_allocations;
  if (netsketch_test_counting) {
    printf("c_program: allocations: %zu over the track's steps, %zu over the other per-frame calls\n",
           track_allocations, other_allocations);
    check(track_allocations == 0 && other_allocations == 0, "the per-frame calls allocate nothing");
  } else {
    printf("c_program: allocations not counted (not glibc, or under a sanitizer)\n");
  }
  check(netsketch_rig_landmark_count(NULL) == 0 && netsketch_rig_stroke_ranges(NULL, ranges, strokes) == 0,
        "NULL rigs have no sizes");
  netsketch_performer_release(performer);
  netsketch_performer_release(NULL);
  netsketch_rig_release(NULL);

  free(ranges), free(neutral_landmarks), free(neutral_sketch), free(landmarks), free(points), free(held);
  free(source_mouth), free(target_mouth);
  if (failures > 0) {
    fprintf(stderr, "c_program: %d checks failed\n", failures);
    return 1;
  }
  printf("c_program: all checks passed\n");
  return 0;
}
