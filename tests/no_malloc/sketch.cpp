#include "no_malloc_guard.hpp"
// Sketch::assign_points, level 3's per-frame copy of the warped stroke points back into a real
// London sketch, allocates nothing, also when it refuses its input (main and the counting
// operator new are in tests/no_malloc.cpp).
#include <doctest/doctest.h>

#include <Eigen/Core>
#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <netsketch/core/sketch.hpp>
#include <netsketch/io/sketch_io.hpp>
#include <string>

using netsketch_test::NoAllocationScope;

namespace {

template <typename T>
void assign_without_allocating() {
  const char* env = std::getenv("NETSKETCH_DATA");
  const std::filesystem::path dir =
      env ? std::filesystem::path(env) : std::filesystem::path(NETSKETCH_TEST_DATA_DIR);
  netsketch::Sketch<T> sketch =
      netsketch::read_sketch_tem<T>(dir / "london/sketch/007.tem", dir / "london/neutral/007.pts");
  const Eigen::Matrix<T, 2, Eigen::Dynamic> rest = sketch.stroke_points();
  const Eigen::Matrix<T, 2, Eigen::Dynamic> moved = rest.array() + T(1.5);
  Eigen::Matrix<T, 2, Eigen::Dynamic> bad = moved;
  bad(1, bad.cols() - 1) = std::numeric_limits<T>::quiet_NaN();
  int failures = 0;
  netsketch::Status bad_size = netsketch::Status::ok, bad_value = netsketch::Status::ok;
  std::size_t allocations = 0;
  {
    NoAllocationScope scope;
    failures += sketch.assign_points(moved) != netsketch::Status::ok;
    failures += sketch.assign_points(rest) != netsketch::Status::ok;
    failures += sketch.assign_points(moved.leftCols(moved.cols())) != netsketch::Status::ok;
    bad_size = sketch.assign_points(moved.leftCols(3));
    bad_value = sketch.assign_points(bad);
    allocations = scope.allocations();
  }
  CHECK(failures == 0);
  CHECK(bad_size == netsketch::Status::size_mismatch);
  CHECK(bad_value == netsketch::Status::non_finite_input);
  CHECK(allocations == 0);
  CHECK(sketch.stroke_points() == moved);
}

}  // namespace

TEST_CASE("no_malloc: Sketch::assign_points") {
  assign_without_allocating<double>();
  assign_without_allocating<float>();
}
