// One controller update through the C ABI, timed from C++: the cases of the Rust criterion
// bench `benches/controller.rs` (`controller_update/<ty>/n=<n>/checked/derived`), with the
// same inputs, gains and period, the controller updated again and again as criterion does.
//
// Run with the release staticlib (crates/satrise-ffi/cpp/bench.sh does all of this):
//   cargo build --release -p satrise-ffi
//   g++ -std=c++17 -O2 -I crates/satrise-ffi/include crates/satrise-ffi/cpp/bench_update.cpp
//       target/release/libsatrise_ffi.a -lpthread -ldl -lm -o target/release/bench_update
//   target/release/bench_update [CALLS_PER_ROUND [ROUNDS]]
// Prints one line per case: the median over ROUNDS of the mean time per call in a round,
// and the fastest and slowest round.
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "satrise.h"

namespace {

// The criterion bench's inputs: x(k, i) = 0.1 ((7k + 3i) mod 11) - 0.5 for q, q', qd, qd';
// A_ij = 0.05 ((i + 2j) mod 5), M = A A^T + I, Mdot = 0.1 (A + A^T); row-major here.
template <typename T>
struct Inputs {
    std::size_t n;
    std::vector<T> q, q_dot, qd, qd_dot, m, m_dot;
    explicit Inputs(std::size_t n_) : n(n_) {
        std::vector<T>* v[4] = {&q, &q_dot, &qd, &qd_dot};
        for (std::size_t k = 0; k < 4; ++k) {
            v[k]->resize(n);
            for (std::size_t i = 0; i < n; ++i)
                (*v[k])[i] = static_cast<T>(0.1 * static_cast<double>((k * 7 + i * 3) % 11) - 0.5);
        }
        auto a = [](std::size_t i, std::size_t j) {
            return 0.05 * static_cast<double>((i + 2 * j) % 5);
        };
        m.resize(n * n);
        m_dot.resize(n * n);
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t j = 0; j < n; ++j) {
                double s = i == j ? 1.0 : 0.0;
                for (std::size_t l = 0; l < n; ++l) s += a(i, l) * a(j, l);
                m[i * n + j] = static_cast<T>(s);
                m_dot[i * n + j] = static_cast<T>((a(i, j) + a(j, i)) * 0.1);
            }
    }
};

volatile double g_sink = 0.0;

template <typename T, typename Storage, typename Gains, typename Init, typename Update>
void bench(const char* ty, std::size_t n, long calls, int rounds, Init init, Update update) {
    Gains g{};
    g.n = n;
    g.alpha1 = 2;
    g.alpha2 = 1;
    g.alpha3 = 20;
    for (std::size_t i = 0; i < n; ++i) g.gamma1[i] = 30;
    g.gamma2 = 20;
    g.beta = 1;
    Storage ctrl{};
    if (init(&ctrl, &g, SATRISE_LAW_DERIVED, nullptr) != SATRISE_STATUS_OK) {
        std::printf("init failed\n");
        std::exit(1);
    }
    const Inputs<T> in(n);
    std::vector<T> u(n);
    const T dt = static_cast<T>(1e-3);
    auto call = [&] {
        return update(&ctrl, n, in.q.data(), in.q_dot.data(), in.qd.data(), in.qd_dot.data(),
                      in.m.data(), in.m_dot.data(), dt, u.data());
    };
    for (long i = 0; i < calls; ++i) call();  // warm-up
    std::vector<double> per_call(static_cast<std::size_t>(rounds));
    for (int r = 0; r < rounds; ++r) {
        double acc = 0.0;
        const auto t0 = std::chrono::steady_clock::now();
        for (long i = 0; i < calls; ++i) {
            if (call() != SATRISE_STATUS_OK) std::exit(1);
            acc += static_cast<double>(u[0]);
        }
        const auto t1 = std::chrono::steady_clock::now();
        g_sink = g_sink + acc;
        per_call[static_cast<std::size_t>(r)] =
            std::chrono::duration<double, std::nano>(t1 - t0).count() / static_cast<double>(calls);
    }
    std::vector<double> sorted = per_call;
    std::sort(sorted.begin(), sorted.end());
    std::printf("through_c_abi/%s/n=%zu/checked/derived: median %.1f ns, rounds %.1f .. %.1f ns "
                "(%d rounds of %ld calls)\n",
                ty, n, sorted[sorted.size() / 2], sorted.front(), sorted.back(), rounds, calls);
}

}  // namespace

int main(int argc, char** argv) {
    const long calls = argc > 1 ? std::atol(argv[1]) : 200000;
    const int rounds = argc > 2 ? std::atoi(argv[2]) : 21;
    if (calls <= 0 || rounds <= 0) {
        std::printf("usage: bench_update [CALLS_PER_ROUND [ROUNDS]]\n");
        return 2;
    }
    for (std::size_t n : {2, 6, 7})
        bench<double, SatriseF64, SatriseGainsF64>("f64", n, calls, rounds, satrise_f64_init,
                                                   satrise_f64_update);
    for (std::size_t n : {2, 6, 7})
        bench<float, SatriseF32, SatriseGainsF32>("f32", n, calls, rounds, satrise_f32_init,
                                                  satrise_f32_update);
    return 0;
}
