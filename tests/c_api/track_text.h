/* The C test programs' shared helpers (c_program.c, tests/readme/c_snippet.c): a track file read
 * into interleaved floats, and the mouth opening of a face. Plain C99; a program-name prefix
 * names the program in every message. */
#ifndef NETSKETCH_TESTS_TRACK_TEXT_H
#define NETSKETCH_TESTS_TRACK_TEXT_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define TRACK_TEXT_LANDMARKS 68

/* The track: "frame x0 y0 ... x67 y67" per line (docs/data.md), into `frames` (room for
 * `max_frames` frames of 136 floats). Returns the frame count; exits 2 naming the file and line
 * on a file that cannot be opened, a short line or more frames than there is room for. */
static long read_track_text(const char* program, const char* path, float* frames, long max_frames) {
  FILE* f = fopen(path, "r");
  if (!f) {
    fprintf(stderr, "%s: %s: cannot open\n", program, path);
    exit(2);
  }
  char line[8192];
  long count = 0;
  while (fgets(line, sizeof line, f)) {
    if (count == max_frames) {
      fprintf(stderr, "%s: %s:%ld: more than %ld frames (the program's room)\n", program, path,
              count + 1, max_frames);
      exit(2);
    }
    char* p = line;
    strtol(p, &p, 10); /* the frame number */
    for (int i = 0; i < 2 * TRACK_TEXT_LANDMARKS; ++i) {
      char* end = p;
      frames[count * 2 * TRACK_TEXT_LANDMARKS + i] = (float)strtod(p, &end);
      if (end == p) {
        fprintf(stderr, "%s: %s:%ld: expected 136 coordinates\n", program, path, count + 1);
        exit(2);
      }
      p = end;
    }
    ++count;
  }
  fclose(f);
  return count;
}

/* The mouth opening: the inner lips' gap (points 62 and 66) over the eye corners' distance (36,
 * 45), so it does not depend on the face's size in the image. */
static double mouth_opening(const float* xy) {
  const double gap = hypot(xy[2 * 66] - xy[2 * 62], xy[2 * 66 + 1] - xy[2 * 62 + 1]);
  const double eyes = hypot(xy[2 * 45] - xy[2 * 36], xy[2 * 45 + 1] - xy[2 * 36 + 1]);
  return gap / eyes;
}

#endif
