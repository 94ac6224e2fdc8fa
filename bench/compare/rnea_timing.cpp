// Time Pinocchio's rnea / crba / aba / computeABADerivatives in C++ on robots/ur5.urdf
// (fixed base, g = [0, 0, -9.81]).
//
// Built against the headers and libraries shipped by the PyPI wheels (pin==4.1.0 brings libpinocchio,
// cmeel-boost, cmeel-urdfdom; Eigen comes from cmeel-eigen==3.4.1). Build and run with
//     bash bench/compare/build_rnea_timing.sh            (binaries go to /tmp, never committed)
// which compiles variants of this one file:
//   wheel    -DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION: the URDF is parsed and rnea/crba/aba run by the
//            precompiled code in libpinocchio_parsers.so / libpinocchio_default.so (the same code the
//            Python bindings run; the wheel is built for baseline x86-64, SSE2);
//   native   -DMODEL_FROM_ARCHIVE, -O3 -march=native: fully header-only, the algorithms are compiled
//            into this file for this CPU. No Pinocchio library is linked (mixing objects built with
//            another Eigen alignment would break the ABI), so the model is read from a Boost text
//            archive that the build script writes with the Python bindings (pinocchio.Model.saveToText
//            of the model parsed from the same URDF; the archive stores doubles round-trip exact).
//   portable as native but -O3 without -march (optional; separates inlining from the instruction set).
//
// Usage: rnea_timing MODEL [calls=100000] [batch=100]
//   MODEL is the URDF (wheel variant) or the text archive (MODEL_FROM_ARCHIVE variants).
// Method: 64 random states (q ~ U[-pi, pi], v, a ~ U[-2, 2], tau ~ U[-20, 20]) are cycled; after
// 20000 warm-up calls, `calls` calls are timed in batches of `batch` back-to-back calls with
// std::chrono::steady_clock; per-call time of a batch = its duration / batch; the median, quartiles
// and minimum over the batches are printed in ns (`abad` is computeABADerivatives). A check line prints
// rnea/crba/aba at a fixed state so the result can be compared with the Python bindings (bench/README.md).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#ifdef MODEL_FROM_ARCHIVE
#include "pinocchio/multibody.hpp"
#include "pinocchio/serialization.hpp"
#else
#include "pinocchio/parsers/urdf.hpp"
#endif
#include "pinocchio/algorithm/joint-configuration.hpp"
#include "pinocchio/algorithm/rnea.hpp"
#include "pinocchio/algorithm/crba.hpp"
#include "pinocchio/algorithm/aba.hpp"
#include "pinocchio/algorithm/aba-derivatives.hpp"

#ifndef VARIANT
#define VARIANT "unnamed"
#endif

namespace {

volatile double g_sink = 0.0;

struct Stats {
  double median, q25, q75, min;
};

Stats stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  auto at = [&](double p) {
    const double idx = p * (v.size() - 1);
    const size_t lo = static_cast<size_t>(std::floor(idx));
    const size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (idx - lo) * (v[hi] - v[lo]);
  };
  return {at(0.5), at(0.25), at(0.75), v.front()};
}

template <class F>
Stats time_it(F &&f, long calls, long batch) {
  for (long i = 0; i < 20000; ++i) f(i);
  const long nb = calls / batch;
  std::vector<double> per_call(nb);
  long k = 0;
  for (long b = 0; b < nb; ++b) {
    const auto t0 = std::chrono::steady_clock::now();
    for (long i = 0; i < batch; ++i, ++k) f(k);
    const auto t1 = std::chrono::steady_clock::now();
    per_call[b] = std::chrono::duration<double, std::nano>(t1 - t0).count() / batch;
  }
  return stats(per_call);
}

}  // namespace

int main(int argc, char **argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s MODEL [calls=100000] [batch=100]\n", argv[0]);
    return 2;
  }
  const long calls = argc > 2 ? std::atol(argv[2]) : 100000;
  const long batch = argc > 3 ? std::atol(argv[3]) : 100;

  pinocchio::Model model;
#ifdef MODEL_FROM_ARCHIVE
  pinocchio::serialization::loadFromText(model, argv[1]);
#else
  std::ifstream in(argv[1]);
  std::stringstream ss;
  ss << in.rdbuf();
  pinocchio::urdf::buildModelFromXML(ss.str(), model);
#endif
  if (model.nv != 6) { std::fprintf(stderr, "unexpected model: nv = %d\n", int(model.nv)); return 1; }
  model.gravity.linear(Eigen::Vector3d(0, 0, -9.81));
  model.gravity.angular().setZero();
  pinocchio::Data data(model);

  const int N = 64;
  std::mt19937_64 gen(42);
  std::uniform_real_distribution<double> uq(-M_PI, M_PI), uv(-2.0, 2.0), ut(-20.0, 20.0);
  std::vector<Eigen::VectorXd> Q(N), V(N), A(N), T(N);
  for (int i = 0; i < N; ++i) {
    Q[i].resize(model.nq); V[i].resize(model.nv); A[i].resize(model.nv); T[i].resize(model.nv);
    for (int j = 0; j < model.nq; ++j) Q[i][j] = uq(gen);
    for (int j = 0; j < model.nv; ++j) { V[i][j] = uv(gen); A[i][j] = uv(gen); T[i][j] = ut(gen); }
  }

  // check line: fixed state q_j = 0.1 (j+1), v_j = 0.5 - 0.2 j, a_j = 1 - 0.3 j, tau_j = 2 j - 5
  {
    Eigen::VectorXd q(model.nq), v(model.nv), a(model.nv), tau(model.nv);
    for (int j = 0; j < model.nv; ++j) { q[j] = 0.1 * (j + 1); v[j] = 0.5 - 0.2 * j; a[j] = 1 - 0.3 * j; tau[j] = 2.0 * j - 5; }
    const Eigen::VectorXd t = pinocchio::rnea(model, data, q, v, a);
    const Eigen::MatrixXd M = pinocchio::crba(model, data, q);
    const Eigen::VectorXd dd = pinocchio::aba(model, data, q, v, tau);
    std::printf("check rnea:");
    for (int j = 0; j < model.nv; ++j) std::printf(" %.15g", t[j]);
    std::printf("\ncheck crba M00 M11 M05: %.15g %.15g %.15g\ncheck aba:", M(0, 0), M(1, 1), M(0, 5));
    for (int j = 0; j < model.nv; ++j) std::printf(" %.15g", dd[j]);
    std::printf("\n");
  }

  const Stats r = time_it([&](long k) {
    pinocchio::rnea(model, data, Q[k & (N - 1)], V[k & (N - 1)], A[k & (N - 1)]);
    g_sink = g_sink + data.tau[0];
  }, calls, batch);
  const Stats c = time_it([&](long k) {
    pinocchio::crba(model, data, Q[k & (N - 1)]);
    g_sink = g_sink + data.M(0, 0);
  }, calls, batch);
  const Stats f = time_it([&](long k) {
    pinocchio::aba(model, data, Q[k & (N - 1)], V[k & (N - 1)], T[k & (N - 1)]);
    g_sink = g_sink + data.ddq[0];
  }, calls, batch);
  // Analytical derivatives of ABA (Carpentier & Mansard 2018): ddq/dq, ddq/dv and M^-1 = ddq/dtau, i.e. the
  // blocks of the linearization [A B] of x' = (v, aba(q, v, tau)); the reference for chain::linearize.
  const Stats d = time_it([&](long k) {
    pinocchio::computeABADerivatives(model, data, Q[k & (N - 1)], V[k & (N - 1)], T[k & (N - 1)]);
    g_sink = g_sink + data.ddq_dq(0, 0) + data.Minv(0, 0);
  }, calls, batch);
  const Stats z = time_it([&](long) {
    const auto t0 = std::chrono::steady_clock::now();
    g_sink = g_sink + static_cast<double>(t0.time_since_epoch().count() & 1);
  }, calls, batch);

  std::printf("variant %s: %ld calls in batches of %ld, ns per call (median [q25, q75] min)\n",
              VARIANT, calls, batch);
  std::printf("rnea  %8.1f [%8.1f, %8.1f] %8.1f\n", r.median, r.q25, r.q75, r.min);
  std::printf("crba  %8.1f [%8.1f, %8.1f] %8.1f\n", c.median, c.q25, c.q75, c.min);
  std::printf("aba   %8.1f [%8.1f, %8.1f] %8.1f\n", f.median, f.q25, f.q75, f.min);
  std::printf("abad  %8.1f [%8.1f, %8.1f] %8.1f\n", d.median, d.q25, d.q75, d.min);
  std::printf("(one steady_clock::now() call, for scale: %.1f ns)\n", z.median);
  return 0;
}
