// satrise from C++: a 1 kHz loop on the planar two-link direct-drive arm of the RISE
// literature (the same model as crates/satrise-sim/src/plants/two_link.rs and the default
// scenario crates/satrise-sim/scenarios/default.toml), controlled through the C ABI by the
// ros2_control-style wrapper of satrise_controller.hpp.
//
// Build (the test crates/satrise-ffi/tests/cpp_example.rs does this):
//   cargo build -p satrise-ffi
//   g++ -std=c++17 -O2 -I crates/satrise-ffi/include -I crates/satrise-ffi/cpp
//       crates/satrise-ffi/cpp/two_link_1khz.cpp target/debug/libsatrise_ffi.a
//       -lpthread -ldl -lm -o target/two_link_1khz      (one line)
// Run: target/two_link_1khz [LOG]   (LOG: every sample's inputs and torque, for the test)
//
// Prints a summary: the tracking error over the last 2 s, the largest |u_i| / gamma1_i,
// an f32 replay of the same inputs, and what a bad sample does.
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "satrise.h"
#include "satrise_controller.hpp"

namespace {

using Vec2 = std::array<double, 2>;
using Mat2 = std::array<double, 4>;  // row-major

// The arm: M(q) q'' + Vm(q, q') q' + F(q') + d(t) = u, G = 0 (horizontal plane).
struct TwoLinkArm {
    double p1 = 3.473, p2 = 0.196, p3 = 0.242;  // kg m^2
    Vec2 fd{5.3, 1.1};                          // viscous, N m s/rad
    Vec2 fs{8.45, 2.35};                        // Coulomb, N m
    double k = 10.0;                            // sharpness of fs tanh(k q'), s/rad

    Mat2 mass_matrix(double q2) const {
        const double c2 = std::cos(q2);
        const double m12 = p2 + p3 * c2;
        return {p1 + 2.0 * p3 * c2, m12, m12, p2};
    }
    Mat2 mass_matrix_dot(double q2, double q2dot) const {
        const double a = -p3 * std::sin(q2) * q2dot;
        return {2.0 * a, a, a, 0.0};
    }
    // Vm(q, q') q' + F(q').
    Vec2 bias(double s2, const Vec2& qd) const {
        const double ps = p3 * s2;
        const double v1 = -ps * qd[1] * qd[0] + -ps * (qd[0] + qd[1]) * qd[1];
        const double v2 = ps * qd[0] * qd[0];
        return {v1 + fd[0] * qd[0] + fs[0] * std::tanh(k * qd[0]),
                v2 + fd[1] * qd[1] + fs[1] * std::tanh(k * qd[1])};
    }
    // q'' = M^-1 (u - d - Vm q' - F).
    Vec2 forward_dynamics(const Vec2& q, const Vec2& qd, const Vec2& tau) const {
        const double s2 = std::sin(q[1]), c2 = std::cos(q[1]);
        const double m11 = p1 + 2.0 * p3 * c2, m12 = p2 + p3 * c2, m22 = p2;
        const Vec2 b = bias(s2, qd);
        const double r1 = tau[0] - b[0], r2 = tau[1] - b[1];
        const double det = m11 * m22 - m12 * m12;
        return {(m22 * r1 - m12 * r2) / det, (m11 * r2 - m12 * r1) / det};
    }
};

// d(t) of the default scenario, N m.
Vec2 disturbance(double t) {
    return {0.5 * std::sin(2.0 * t) + 0.3, 0.2 * std::sin(3.0 * t + 1.5707963267948966)};
}

// qd_i = A_i sin(t) (1 - exp(-c t^3)), the smooth-start sinusoid of the default scenario.
class SmoothSine final : public satrise::Reference<2> {
public:
    void sample(double t, Vec2& qd, Vec2& qd_dot) const override {
        const double e = std::exp(-c_ * t * t * t);
        const double s = 1.0 - e, s_dot = 3.0 * c_ * t * t * e;
        for (int i = 0; i < 2; ++i) {
            qd[i] = amp_[i] * std::sin(t) * s;
            qd_dot[i] = amp_[i] * (std::cos(t) * s + std::sin(t) * s_dot);
        }
    }

private:
    Vec2 amp_{0.7, 1.2};
    double c_ = 0.3;
};

// The controller's model of the arm: here exact (the same parameters as the plant).
class ArmModel final : public satrise::InertiaModel<2> {
public:
    explicit ArmModel(const TwoLinkArm& arm) : arm_(arm) {}
    void mass_matrix(const Vec2& q, Mat2& m) const override { m = arm_.mass_matrix(q[1]); }
    void mass_matrix_dot(const Vec2& q, const Vec2& q_dot, Mat2& m_dot) const override {
        m_dot = arm_.mass_matrix_dot(q[1], q_dot[1]);
    }

private:
    const TwoLinkArm& arm_;
};

// The "hardware": the arm's state, integrated by RK4 with the effort held over a period.
struct Hardware {
    Vec2 position{0.5, -0.5};
    Vec2 velocity{0.0, 0.0};
    Vec2 effort{0.0, 0.0};

    void step(const TwoLinkArm& arm, double t, double h) {
        auto f = [&](double s, const Vec2& q, const Vec2& v, Vec2& dq, Vec2& dv) {
            const Vec2 d = disturbance(s);
            const Vec2 tau{effort[0] - d[0], effort[1] - d[1]};
            dq = v;
            dv = arm.forward_dynamics(q, v, tau);
        };
        Vec2 k1q, k1v, k2q, k2v, k3q, k3v, k4q, k4v, q, v;
        f(t, position, velocity, k1q, k1v);
        for (int i = 0; i < 2; ++i) {
            q[i] = position[i] + 0.5 * h * k1q[i];
            v[i] = velocity[i] + 0.5 * h * k1v[i];
        }
        f(t + 0.5 * h, q, v, k2q, k2v);
        for (int i = 0; i < 2; ++i) {
            q[i] = position[i] + 0.5 * h * k2q[i];
            v[i] = velocity[i] + 0.5 * h * k2v[i];
        }
        f(t + 0.5 * h, q, v, k3q, k3v);
        for (int i = 0; i < 2; ++i) {
            q[i] = position[i] + h * k3q[i];
            v[i] = velocity[i] + h * k3v[i];
        }
        f(t + h, q, v, k4q, k4v);
        for (int i = 0; i < 2; ++i) {
            position[i] += h / 6.0 * (k1q[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i]);
            velocity[i] += h / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
        }
    }
};

constexpr double kDt = 1e-3;     // 1 kHz
constexpr int kSteps = 10000;    // 10 s
constexpr double kGamma1[2] = {30.0, 8.0};

SatriseGainsF64 default_gains() {
    SatriseGainsF64 g{};
    g.n = 2;
    g.alpha1 = 6.0;
    g.alpha2 = 1.0;
    g.alpha3 = 40.0;
    g.gamma1[0] = kGamma1[0];
    g.gamma1[1] = kGamma1[1];
    g.gamma2 = 40.0;
    g.beta = 26.0;
    return g;
}

}  // namespace

int main(int argc, char** argv) {
    std::FILE* log = argc > 1 ? std::fopen(argv[1], "w") : nullptr;
    if (argc > 1 && log == nullptr) {
        std::perror(argv[1]);
        return 2;
    }

    const TwoLinkArm arm;
    const ArmModel model(arm);
    const SmoothSine reference;
    Hardware hw;
    satrise::SatRiseEffortController<2>::Interfaces io;
    for (int i = 0; i < 2; ++i) {
        io.position[i] = &hw.position[i];
        io.velocity[i] = &hw.velocity[i];
        io.effort[i] = &hw.effort[i];
    }
    satrise::SatRiseEffortController<2> controller(model, reference, io);
    if (controller.on_configure(default_gains(), SATRISE_LAW_DERIVED) !=
            satrise::CallbackReturn::SUCCESS ||
        controller.on_activate() != satrise::CallbackReturn::SUCCESS) {
        std::printf("configure failed: %s\n", controller.last_error().message);
        return 1;
    }

    // The f32 controller replays the same inputs, rounded to float.
    SatriseGainsF32 g32{};
    const SatriseGainsF64 g64 = default_gains();
    g32.n = 2;
    g32.alpha1 = static_cast<float>(g64.alpha1);
    g32.alpha2 = static_cast<float>(g64.alpha2);
    g32.alpha3 = static_cast<float>(g64.alpha3);
    g32.gamma1[0] = static_cast<float>(g64.gamma1[0]);
    g32.gamma1[1] = static_cast<float>(g64.gamma1[1]);
    g32.gamma2 = static_cast<float>(g64.gamma2);
    g32.beta = static_cast<float>(g64.beta);
    SatriseF32 ctrl32{};
    if (satrise_f32_init(&ctrl32, &g32, SATRISE_LAW_DERIVED, nullptr) != SATRISE_STATUS_OK) {
        std::printf("f32 init failed\n");
        return 1;
    }

    double max_ratio = 0.0, max_ratio32 = 0.0, late_error = 0.0;
    int errors = 0;
    for (int k = 0; k < kSteps; ++k) {
        const double t = k * kDt;
        if (controller.update(t, kDt) != satrise::ReturnType::OK) ++errors;
        const satrise::Sample<2>& s = controller.last_sample();

        std::array<float, 2> q, qv, qd, qdv, u32;
        std::array<float, 4> m, md;
        for (int i = 0; i < 2; ++i) {
            q[i] = static_cast<float>(s.q[i]);
            qv[i] = static_cast<float>(s.q_dot[i]);
            qd[i] = static_cast<float>(s.qd[i]);
            qdv[i] = static_cast<float>(s.qd_dot[i]);
        }
        for (int i = 0; i < 4; ++i) {
            m[i] = static_cast<float>(s.m[i]);
            md[i] = static_cast<float>(s.m_dot[i]);
        }
        if (satrise_f32_update(&ctrl32, 2, q.data(), qv.data(), qd.data(), qdv.data(), m.data(),
                               md.data(), static_cast<float>(kDt), u32.data()) !=
            SATRISE_STATUS_OK)
            ++errors;

        for (int i = 0; i < 2; ++i) {
            const double r = std::fabs(hw.effort[i]) / kGamma1[i];
            if (r > max_ratio) max_ratio = r;
            const double r32 = std::fabs(static_cast<double>(u32[i])) / kGamma1[i];
            if (r32 > max_ratio32) max_ratio32 = r32;
            if (t >= 8.0 && std::fabs(s.qd[i] - s.q[i]) > late_error)
                late_error = std::fabs(s.qd[i] - s.q[i]);
        }
        if (log != nullptr) {
            // %.17g round-trips every double, %.9g every float.
            std::fprintf(log, "%.17g", t);
            for (double x : s.q) std::fprintf(log, " %.17g", x);
            for (double x : s.q_dot) std::fprintf(log, " %.17g", x);
            for (double x : s.qd) std::fprintf(log, " %.17g", x);
            for (double x : s.qd_dot) std::fprintf(log, " %.17g", x);
            for (double x : s.m) std::fprintf(log, " %.17g", x);
            for (double x : s.m_dot) std::fprintf(log, " %.17g", x);
            std::fprintf(log, " %.17g %.17g", hw.effort[0], hw.effort[1]);
            std::fprintf(log, " %.9g %.9g\n", static_cast<double>(u32[0]),
                         static_cast<double>(u32[1]));
        }
        hw.step(arm, t, kDt);
    }
    if (log != nullptr) std::fclose(log);

    std::printf("steps %d dt %g errors %d\n", kSteps, kDt, errors);
    std::printf("max |e1| over t >= 8 s: %.6g rad\n", late_error);
    std::printf("max |u_i|/gamma1_i: f64 %.17g f32 %.9g\n", max_ratio, max_ratio32);
    std::printf("bound holds: %s\n", (max_ratio <= 1.0 && max_ratio32 <= 1.0) ? "yes" : "no");

    // A bad sample: NaN in q. The update is refused with zero effort, the controller
    // latches Faulted and keeps the first cause, and refuses every update until reset.
    hw.position[0] = std::nan("");
    const satrise::ReturnType r1 = controller.update(kSteps * kDt, kDt);
    SatriseErrorDetail detail{};
    const SatriseStatus fault = controller.controller().fault(&detail);
    std::printf("nan sample: return %s status %d (%s) which %u effort %g %g mode %u\n",
                r1 == satrise::ReturnType::OK ? "OK" : "ERROR",
                static_cast<int>(controller.last_status()),
                satrise_status_message(static_cast<int32_t>(controller.last_status())),
                detail.which, hw.effort[0], hw.effort[1],
                static_cast<unsigned>(controller.controller().mode()));
    std::printf("fault: status %d message \"%s\"\n", static_cast<int>(fault), detail.message);
    hw.position[0] = 0.0;
    controller.update((kSteps + 1) * kDt, kDt);
    std::printf("next sample while faulted: status %d effort %g %g\n",
                static_cast<int>(controller.last_status()), hw.effort[0], hw.effort[1]);
    controller.on_activate();
    std::printf("after on_activate: mode %u\n",
                static_cast<unsigned>(controller.controller().mode()));
    return (errors == 0 && max_ratio <= 1.0 && max_ratio32 <= 1.0) ? 0 : 1;
}
