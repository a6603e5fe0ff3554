// A user's program: includes the umbrella header and solves one small simplex QP.
#include <netsketch/netsketch.hpp>

#include <cstdio>

int main() {
  Eigen::Matrix3d H = Eigen::Matrix3d::Identity();
  Eigen::Vector3d f(-0.5, 0.0, 0.0), a;
  netsketch::SimplexQP<double, 3> qp;
  if (qp.set_hessian(H) != netsketch::Status::ok || qp.solve(f, a) != netsketch::Status::ok)
    return 1;
  // min 1/2 |a|^2 - a0/2 on the simplex: a = (2/3, 1/6, 1/6).
  std::printf("netsketch %s: a = %.6f %.6f %.6f\n", NETSKETCH_VERSION_STRING, a(0), a(1), a(2));
  return std::abs(a(0) - 2.0 / 3.0) < 1e-12 ? 0 : 1;
}
