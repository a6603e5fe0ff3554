/// @file
/// ExamplePair: one identity's neutral face and one expression face, in pixel coordinates, as the
/// readers (pair directories, the ICT model) produce them.
#pragma once

#include <netsketch/config.hpp>

#include <Eigen/Core>
#include <string>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// One example pair as read from a source, before any alignment: both faces in the source's pixel
/// frame (x right, y down, like dlib's output), with the same landmarks in the same order.
/// A plain value; the model code (ExampleSet, ExampleDatabase) takes the faces from here.
template <typename Scalar = double>
struct ExamplePair {
  /// Unique across sources: prefixed by the source ("london/001", "ict/007").
  std::string identity;
  /// What the expression face shows ("smiling", "happiness", ...).
  std::string label;
  Eigen::Matrix<Scalar, 2, Eigen::Dynamic> neutral;
  Eigen::Matrix<Scalar, 2, Eigen::Dynamic> expression;
  /// Where the pair came from, for messages: the two file paths, or "ict:<model file> ...".
  std::string origin;
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
