/* The README's C snippet, compiled exactly as printed (extract_snippets.py copies it out of
 * README.md) and run from the folder holding the data (data/): building the rig from the data
 * files, or loading a baked one when a path is given. The snippet steps a track's frames; its
 * last output must be finite, and the target's mouth opened where the performer's is.
 *
 *   c_snippet TRACK_FILE [RIG_FILE] */
#include <netsketch.h>

#include "track_text.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define MAX_FRAMES 2000

/* The snippet, in a function of what it is given; out_xy receives the last frame's landmarks. */
static int run_snippet(const char* rig_file, const float* rest_xy, const float* frames_xy, size_t frame_count,
                       double fps, float* out_xy) {
#include "c_api.inc"
  return s == NETSKETCH_OK && m > 0 ? 0 : 1;
}

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    fprintf(stderr, "usage: c_snippet TRACK_FILE [RIG_FILE]\n");
    return 2;
  }
  static float frames[MAX_FRAMES * 2 * TRACK_TEXT_LANDMARKS];
  const long count = read_track_text("c_snippet", argv[1], frames, MAX_FRAMES);
  if (count < 2) {
    fprintf(stderr, "c_snippet: %s: expected at least 2 frames, found %ld\n", argv[1], count);
    return 2;
  }
  long widest = 1;
  for (long f = 1; f < count; ++f)
    if (mouth_opening(frames + f * 136) > mouth_opening(frames + widest * 136)) widest = f;
  float rest_out[136], open_out[136];
  /* The rest frame alone gives the target at rest; the frames up to the widest mouth open it. */
  const char* rig = argc == 3 ? argv[2] : NULL;
  if (run_snippet(rig, frames, frames, 1, 30.0, rest_out) != 0 ||
      run_snippet(rig, frames, frames, (size_t)widest + 1, 30.0, open_out) != 0) {
    fprintf(stderr, "c_snippet: FAILED: the snippet did not step a frame\n");
    return 1;
  }
  for (int i = 0; i < 136; ++i)
    if (!isfinite(rest_out[i]) || !isfinite(open_out[i])) {
      fprintf(stderr, "c_snippet: FAILED: coordinate %d is not finite\n", i);
      return 1;
    }
  const double rest = mouth_opening(rest_out), open = mouth_opening(open_out);
  if (!(open > rest + 0.1)) {
    fprintf(stderr, "c_snippet: FAILED: the mouth opening went from %.3f only to %.3f\n", rest, open);
    return 1;
  }
  printf("c_snippet: %s: the mouth opening %.3f at rest, %.3f on frame %ld\n",
         argc == 3 ? "a baked rig" : "a rig from the data files", rest, open, widest);
  return 0;
}
