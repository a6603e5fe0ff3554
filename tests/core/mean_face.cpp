// Tests for core/mean_face.hpp: the table is ICT-FaceKit's generic neutral mesh as the shipped
// model file has it, value for value, and ibug68()'s mean_face is that table in image axes.
#include <doctest/doctest.h>

#include "test_data.hpp"

#include <netsketch/core/layout.hpp>
#include <netsketch/core/mean_face.hpp>

#include <fstream>
#include <sstream>
#include <string>

TEST_CASE("core/mean_face: the table is ICT-FaceKit's generic neutral, as the shipped file has it") {
  std::ifstream in(netsketch_test::require_data("ict/ict_lm68.txt"));
  REQUIRE(in);
  std::string line;
  bool found = false;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string name;
    fields >> name;
    if (name != "generic_neutral_mesh") continue;
    found = true;
    for (int j = 0; j < 68; ++j)
      for (int c = 0; c < 3; ++c) {
        double v = 0;
        REQUIRE(static_cast<bool>(fields >> v));
        CHECK(netsketch::ibug68_ict_neutral()[std::size_t(j)][std::size_t(c)] == v);
      }
    double extra = 0;
    CHECK_FALSE(static_cast<bool>(fields >> extra));
  }
  CHECK(found);
  // ibug68()'s mean_face is the table in image axes: y and z flipped.
  const netsketch::Layout layout = netsketch::ibug68();
  REQUIRE(layout.mean_face.size() == 68);
  CHECK(layout.mean_face[8][1] == -netsketch::ibug68_ict_neutral()[8][1]);
  CHECK(layout.mean_face[8][1] > layout.mean_face[30][1]);  // the chin below the nose tip
  CHECK(layout.mean_face[30][2] < layout.mean_face[0][2]);  // the nose tip nearer the camera than the ear
}
