// Times Pinocchio C++ (from the `pin` wheel) on a URDF: crba, nonLinearEffects (C q' + G), both,
// and rnea, -O3, no -march=native (the wheel's libraries are built without it; mixing changes
// Eigen's alignment ABI). Built and run by benches/pinocchio_timing.sh.
#include <pinocchio/parsers/urdf.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <chrono>
#include <iostream>
int main(int argc, char** argv) {
  pinocchio::Model model;
  pinocchio::urdf::buildModel(argv[1], model);
  pinocchio::Data data(model);
  Eigen::VectorXd q(model.nq), v(model.nv), a(model.nv);
  for (int i = 0; i < model.nq; ++i) q[i] = 0.3 + 0.1 * i;
  for (int i = 0; i < model.nv; ++i) { v[i] = 0.5 - 0.07 * i; a[i] = -0.2 + 0.05 * i; }
  const int N = 200000;
  double sink = 0;
  auto time = [&](const char* name, auto f) {
    for (int k = 0; k < 10000; ++k) f();
    auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < N; ++k) { f(); sink += data.M(0, 0) + data.nle[0] + data.tau[0]; }
    auto t1 = std::chrono::steady_clock::now();
    std::cout << name << " " << std::chrono::duration<double, std::nano>(t1 - t0).count() / N << " ns\n";
  };
  time("crba", [&] { pinocchio::crba(model, data, q); });
  time("nonLinearEffects", [&] { pinocchio::nonLinearEffects(model, data, q, v); });
  time("crba+nle", [&] { pinocchio::crba(model, data, q); pinocchio::nonLinearEffects(model, data, q, v); });
  time("rnea", [&] { pinocchio::rnea(model, data, q, v, a); });
  std::cerr << sink << "\n";
}
