/// @file
/// Per-frame NET problems built from real data, shared by the benchmarks: the examples are London
/// smiles transferred onto a London target (offset F_i), the signal is a real tracked performance
/// (the Pexels track) moved onto the same target, frame by frame.
#pragma once

#include <netsketch/core/alignment.hpp>
#include <netsketch/core/layout.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/io/pts.hpp>
#include <netsketch/io/track.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace netsketch_bench {

namespace fs = std::filesystem;

/// $NETSKETCH_DATA, else the directory CMake was configured with. Exits with a clear message
/// when the data is not there: a benchmark on made-up data would measure something else.
inline fs::path data_dir() {
  const fs::path dir = std::getenv("NETSKETCH_DATA") ? fs::path(std::getenv("NETSKETCH_DATA"))
                                                     : fs::path(NETSKETCH_BENCH_DATA_DIR);
  for (const char* needed : {"london/neutral", "london/smiling", "tracks/pexels_woman.lm68.txt"})
    if (!fs::exists(dir / needed)) {
      std::fprintf(stderr,
                   "netsketch bench: real data missing: %s\n"
                   "  set NETSKETCH_DATA to the directory holding london/ and tracks/ "
                   "(see docs/data.md)\n",
                   (dir / needed).string().c_str());
      std::exit(2);
    }
  return dir;
}

/// The per-frame problem of Eq. 3 on d coordinates (all 136, or the 20 of both brows).
struct RealProblem {
  Eigen::MatrixXd E;                    ///< d x K synthesised examples t + (smile_i - neutral_i)
  Eigen::MatrixXd N;                    ///< d x K neighbours' neutral faces
  Eigen::VectorXd t;                    ///< d, the target's neutral face
  std::vector<Eigen::VectorXd> frames;  ///< d, the performance moved onto the target
  double lambda = 0.5;
};

/// Which coordinates of the 136 a problem of dimension d uses: all, or the 10 brow points.
inline std::vector<Eigen::Index> coordinate_rows(Eigen::Index d) {
  std::vector<Eigen::Index> rows;
  if (d == 136) {
    for (Eigen::Index i = 0; i < 136; ++i) rows.push_back(i);
  } else if (d == 20) {
    for (Eigen::Index p = 17; p <= 26; ++p) rows.insert(rows.end(), {2 * p, 2 * p + 1});
  } else {
    std::fprintf(stderr, "netsketch bench: d must be 20 or 136, got %ld\n", long(d));
    std::exit(2);
  }
  return rows;
}

inline Eigen::VectorXd select(const Eigen::Ref<const Eigen::VectorXd>& flat,
                              const std::vector<Eigen::Index>& rows) {
  Eigen::VectorXd out(Eigen::Index(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) out(Eigen::Index(i)) = flat(rows[i]);
  return out;
}

/// Builds the problem for K examples of dimension d. The target is the last London identity,
/// never one of its own examples.
inline RealProblem real_problem(Eigen::Index k, Eigen::Index d) {
  const fs::path dir = data_dir();
  std::vector<std::string> ids;
  for (const auto& entry : fs::directory_iterator(dir / "london/neutral"))
    if (entry.path().extension() == ".pts") ids.push_back(entry.path().stem().string());
  std::sort(ids.begin(), ids.end());
  if (Eigen::Index(ids.size()) < k + 1) {
    std::fprintf(stderr, "netsketch bench: need %ld London identities, found %zu\n", long(k + 1),
                 ids.size());
    std::exit(2);
  }
  const netsketch::Layout layout = netsketch::ibug68();
  const auto rows = coordinate_rows(d);
  auto aligned = [&](const netsketch::Shape<double>& face) {
    const auto T = netsketch::canonical_transform(face, layout);
    return netsketch::Shape<double>(T.apply(face));
  };

  RealProblem p;
  const netsketch::Shape<double> target = aligned(netsketch::read_pts(dir / "london/neutral" / (ids.back() + ".pts")));
  p.t = select(netsketch::as_flat(target), rows);
  p.E.resize(d, k);
  p.N.resize(d, k);
  for (Eigen::Index j = 0; j < k; ++j) {
    const auto neutral = netsketch::read_pts(dir / "london/neutral" / (ids[j] + ".pts"));
    const auto smile = netsketch::read_pts(dir / "london/smiling" / (ids[j] + ".pts"));
    const auto pair = netsketch::normalize_pair(neutral, smile, layout);
    p.N.col(j) = select(netsketch::as_flat(pair.neutral), rows);
    // Offset F_i applied to the target: its neutral plus neighbour i's smile displacement.
    p.E.col(j) = p.t + select(netsketch::as_flat(pair.expression), rows) - p.N.col(j);
  }
  // The performance: each frame aligned by its own eye corners (head motion removed), its
  // motion relative to the first frame added to the target's neutral face.
  const auto track = netsketch::read_track(dir / "tracks/pexels_woman.lm68.txt");
  netsketch::Shape<double> first;
  for (Eigen::Index f = 0; f < track.size(); ++f) {
    const netsketch::Shape<double> frame = aligned(netsketch::Shape<double>(track.shape(f)));
    if (f == 0) first = frame;
    netsketch::Shape<double> moved = target + (frame - first);
    p.frames.push_back(select(netsketch::as_flat(moved), rows));
  }
  return p;
}

/// Level 1's problem (special case 1, Eq. 5): the performer's own K key frames, evenly spaced
/// over the Pexels track, as the examples, and every frame as the signal, lambda = 0. The signal
/// stays near the examples' hull, so the optimal supports are larger than in real_problem().
inline RealProblem blend_problem(Eigen::Index k, Eigen::Index d) {
  const fs::path dir = data_dir();
  const netsketch::Layout layout = netsketch::ibug68();
  const auto rows = coordinate_rows(d);
  const auto track = netsketch::read_track(dir / "tracks/pexels_woman.lm68.txt");
  RealProblem p;
  for (Eigen::Index f = 0; f < track.size(); ++f) {
    const netsketch::Shape<double> face(track.shape(f));
    const auto T = netsketch::canonical_transform(face, layout);
    p.frames.push_back(select(netsketch::as_flat(netsketch::Shape<double>(T.apply(face))), rows));
  }
  const Eigen::Index count = Eigen::Index(p.frames.size());
  p.E.resize(d, k);
  for (Eigen::Index j = 0; j < k; ++j)
    p.E.col(j) = p.frames[std::size_t(k == 1 ? 0 : j * (count - 1) / (k - 1))];
  p.N = p.E;
  p.t = p.E.col(0);
  p.lambda = 0;
  return p;
}

}  // namespace netsketch_bench
