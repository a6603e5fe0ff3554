// Tests for model/net_parameters.hpp: the defaults are the paper's (k = 10, lambda = 1), and the
// selection's default grid can choose them, can choose lambda = 0 (special case 2, Eq. 8), and is
// a grid a search can walk (ascending, no repeats, k >= 1, lambda >= 0). The header stands alone:
// settings structs hold these without the model or the cross-validation.
#include <netsketch/model/net_parameters.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <vector>

namespace {
template <typename T>
bool strictly_ascending(const std::vector<T>& v) {
  return std::adjacent_find(v.begin(), v.end(), [](const T& a, const T& b) { return !(a < b); }) == v.end();
}
}  // namespace

TEST_CASE("model/net_parameters: the defaults are the paper's") {
  const netsketch::NETParameters p;
  CHECK(p.k == 10);
  CHECK(p.lambda == 1.0);
}

TEST_CASE("model/net_parameters: the default selection grid holds the paper's values and lambda = 0") {
  const netsketch::SelectionSettings s;
  CHECK(std::find(s.k.begin(), s.k.end(), 10) != s.k.end());
  CHECK(std::find(s.lambda.begin(), s.lambda.end(), 1.0) != s.lambda.end());
  CHECK(std::find(s.lambda.begin(), s.lambda.end(), 0.0) != s.lambda.end());
  CHECK(strictly_ascending(s.k));
  CHECK(strictly_ascending(s.lambda));
  CHECK(s.k.front() >= 1);
  CHECK(s.lambda.front() >= 0);
  CHECK(s.variance > 0);
  CHECK(s.trials >= 1);
  CHECK(s.folds == 0);  // every identity held out in turn
}
