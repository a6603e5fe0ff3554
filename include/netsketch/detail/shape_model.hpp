/// @file
/// Internals shared by the linear shape models (morphable model, ASM): the checks of an example
/// matrix and of a per-frame shape, and the flat <-> 2 x n index map. Not API.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/detail/report.hpp>
#include <netsketch/status.hpp>

#include <Eigen/Core>

#include <cmath>
#include <string>

namespace netsketch {
inline namespace NETSKETCH_ABI {
namespace detail {

/// The checks of a d x K example matrix (columns: faces flattened x0 y0 x1 y1 ..., the layout
/// of ExampleSet::expression_matrix): d even and >= 2, K >= 1, every entry finite. `name` is the
/// argument's name in the message. Reports through `report` (detail/report.hpp); the
/// IgnoreIssue path never allocates.
template <typename D, typename Report>
Status check_example_matrix(const char* name, const Eigen::MatrixBase<D>& examples,
                            Report report) {
  using std::to_string;
  if (examples.rows() < 2 || examples.rows() % 2 != 0) {
    report(Status::size_mismatch, [&] {
      return std::string(name) +
             ": expected an even number >= 2 of rows (x and y of each landmark), got " +
             to_string(examples.rows());
    });
    return Status::size_mismatch;
  }
  if (examples.cols() < 1) {
    report(Status::degenerate_input, [&] {
      return std::string(name) + ": expected at least 1 example (column), got 0";
    });
    return Status::degenerate_input;
  }
  for (Eigen::Index j = 0; j < examples.cols(); ++j)
    for (Eigen::Index i = 0; i < examples.rows(); ++i)
      if (!netsketch::is_finite(examples(i, j))) {
        report(Status::non_finite_input, [&] {
          return std::string(name) + ": example " + to_string(j) + ", landmark " +
                 to_string(i / 2) + " is not finite";
        });
        return Status::non_finite_input;
      }
  return Status::ok;
}

/// The per-frame checks of reconstruct(noisy, out): both 2 x n, noisy finite. Order: sizes
/// first (a wrong size is a wiring bug), then finiteness. Never allocates, never throws.
template <typename DS, typename DO>
Status check_frame(const Eigen::MatrixBase<DS>& noisy, const Eigen::MatrixBase<DO>& out,
                   Eigen::Index points) noexcept {
  if (noisy.rows() != 2 || noisy.cols() != points || out.rows() != 2 || out.cols() != points)
    return Status::size_mismatch;
  for (Eigen::Index j = 0; j < points; ++j)
    if (!netsketch::is_finite(noisy(0, j)) ||
        !netsketch::is_finite(noisy(1, j)))
      return Status::non_finite_input;
  return Status::ok;
}

/// The checks of one 2 x n face given offline: 2 rows, at least 1 landmark (or exactly
/// `expected_count` when that is >= 0), every coordinate finite. The message names `name`
/// ("source_neutral: expected 68 landmarks, got 67"). The IgnoreIssue path never allocates.
template <typename D, typename Report>
Status check_model_face(const char* name, const Eigen::MatrixBase<D>& face, Eigen::Index expected_count,
                  Report report) {
  using std::to_string;
  if (face.rows() != 2) {
    report(Status::size_mismatch, [&] {
      return std::string(name) + ": expected 2 coordinates per landmark, got " +
             to_string(face.rows());
    });
    return Status::size_mismatch;
  }
  if (expected_count >= 0 && face.cols() != expected_count) {
    report(Status::size_mismatch, [&] {
      return std::string(name) + ": expected " + to_string(expected_count) + " landmarks, got " +
             to_string(face.cols());
    });
    return Status::size_mismatch;
  }
  if (face.cols() < 1) {
    report(Status::degenerate_input,
           [&] { return std::string(name) + ": expected at least 1 landmark, got 0"; });
    return Status::degenerate_input;
  }
  for (Eigen::Index j = 0; j < face.cols(); ++j)
    for (Eigen::Index i = 0; i < 2; ++i)
      if (!netsketch::is_finite(face(i, j))) {
        report(Status::non_finite_input, [&] {
          return std::string(name) + ": landmark " + to_string(j) + " is not finite";
        });
        return Status::non_finite_input;
      }
  return Status::ok;
}

}  // namespace detail
}  // namespace NETSKETCH_ABI
}  // namespace netsketch
