/// @file
/// The shipped ICT-FaceKit landmark model, read once for the tests of io/ict.hpp and
/// io/ict_pairs.hpp.
#pragma once

#include "test_data.hpp"

#include <netsketch/io/ict.hpp>

namespace netsketch_test {

inline const netsketch::IctModel<>& shipped_ict_model() {
  static const netsketch::IctModel<> model = netsketch::read_ict_model(require_data("ict/ict_lm68.txt"));
  return model;
}

}  // namespace netsketch_test
