// satrise in a C++ control stack: an RAII handle over the C ABI and a ros2_control-style
// effort controller built on it. Header-only, C++17, no allocation after configuration,
// no exceptions on the real-time path, no ROS install needed.
//
// How SatRiseEffortController maps onto a real ros2_control controller
// (controller_interface::ControllerInterface):
//   on_configure()  -> read parameters (gains, law), satrise::Controller::init
//   on_activate()   -> reset the controller, claim the effort command interfaces
//   update(t, dt)   -> read position/velocity state interfaces, evaluate M(q), Mdot from the
//                      robot model (KDL, Pinocchio, ...), sample the reference, call
//                      satrise_f64_update, write the torque to the effort command interfaces
//   on_deactivate() -> write zero effort
// Here the state and command interfaces are plain pointers into the example's "hardware",
// the model and the reference are small interfaces the example implements.
#ifndef SATRISE_CONTROLLER_HPP
#define SATRISE_CONTROLLER_HPP

#include <array>
#include <cstddef>

#include "satrise.h"

namespace satrise {

// One f64 controller in storage owned by this object (no heap). Not copyable while in use
// by another thread; one thread at a time (see the header's thread-safety notes).
class Controller {
public:
    Controller() = default;

    // Validates the gains; on error `err` says why and the controller holds nothing.
    SatriseStatus init(const SatriseGainsF64& gains, SatriseLaw law, SatriseErrorDetail* err) {
        return satrise_f64_init(&storage_, &gains, static_cast<uint32_t>(law), err);
    }

    // One update; on error the torque `u` is zero and the controller latches Faulted.
    SatriseStatus update(std::size_t n, const double* q, const double* q_dot, const double* qd,
                         const double* qd_dot, const double* m, const double* m_dot, double dt,
                         double* u) {
        return satrise_f64_update(&storage_, n, q, q_dot, qd, qd_dot, m, m_dot, dt, u);
    }

    SatriseStatus reset() { return satrise_f64_reset(&storage_); }
    SatriseMode mode() const { return satrise_f64_mode(&storage_); }
    std::size_t dof() const { return satrise_f64_dof(&storage_); }

    // The latched fault (SATRISE_STATUS_OK if none) and its message.
    SatriseStatus fault(SatriseErrorDetail* detail) const {
        return satrise_f64_fault(&storage_, detail);
    }

private:
    SatriseF64 storage_{};
};

// The mirror of controller_interface::return_type and CallbackReturn.
enum class ReturnType { OK, ERROR };
enum class CallbackReturn { SUCCESS, FAILURE, ERROR };

// What a robot model provides: M(q) and Mdot(q, q'), row-major n x n.
template <std::size_t N>
class InertiaModel {
public:
    virtual ~InertiaModel() = default;
    virtual void mass_matrix(const std::array<double, N>& q,
                             std::array<double, N * N>& m) const = 0;
    virtual void mass_matrix_dot(const std::array<double, N>& q,
                                 const std::array<double, N>& q_dot,
                                 std::array<double, N * N>& m_dot) const = 0;
};

// What a reference (trajectory) provides at time t.
template <std::size_t N>
class Reference {
public:
    virtual ~Reference() = default;
    virtual void sample(double t, std::array<double, N>& qd,
                        std::array<double, N>& qd_dot) const = 0;
};

// The inputs of the last update, for logging.
template <std::size_t N>
struct Sample {
    std::array<double, N> q{}, q_dot{}, qd{}, qd_dot{};
    std::array<double, N * N> m{}, m_dot{};
    double dt = 0.0;
};

// A ros2_control-style effort controller for N joints.
template <std::size_t N>
class SatRiseEffortController {
public:
    // The "loaned interfaces": where the hardware's joint positions and velocities are read
    // and the joint efforts written (in ros2_control, LoanedStateInterface and
    // LoanedCommandInterface).
    struct Interfaces {
        std::array<const double*, N> position{};
        std::array<const double*, N> velocity{};
        std::array<double*, N> effort{};
    };

    SatRiseEffortController(const InertiaModel<N>& model, const Reference<N>& reference,
                            Interfaces interfaces)
        : model_(model), reference_(reference), io_(interfaces) {}

    CallbackReturn on_configure(const SatriseGainsF64& gains, SatriseLaw law) {
        if (gains.n != N) return CallbackReturn::FAILURE;
        return ctrl_.init(gains, law, &last_error_) == SATRISE_STATUS_OK
                   ? CallbackReturn::SUCCESS
                   : CallbackReturn::FAILURE;
    }

    CallbackReturn on_activate() {
        return ctrl_.reset() == SATRISE_STATUS_OK ? CallbackReturn::SUCCESS
                                                  : CallbackReturn::ERROR;
    }

    CallbackReturn on_deactivate() {
        write_effort(std::array<double, N>{});
        return CallbackReturn::SUCCESS;
    }

    // The real-time update: time and period in s. Returns ERROR (with zero effort written)
    // when the controller refuses the sample; it then stays faulted until on_activate().
    ReturnType update(double time, double period) {
        for (std::size_t i = 0; i < N; ++i) {
            last_.q[i] = *io_.position[i];
            last_.q_dot[i] = *io_.velocity[i];
        }
        model_.mass_matrix(last_.q, last_.m);
        model_.mass_matrix_dot(last_.q, last_.q_dot, last_.m_dot);
        reference_.sample(time, last_.qd, last_.qd_dot);
        last_.dt = period;
        std::array<double, N> u{};
        last_status_ = ctrl_.update(N, last_.q.data(), last_.q_dot.data(), last_.qd.data(),
                                    last_.qd_dot.data(), last_.m.data(), last_.m_dot.data(),
                                    period, u.data());
        write_effort(u);
        if (last_status_ != SATRISE_STATUS_OK) {
            ctrl_.fault(&last_error_);  // real-time safe: no allocation, no I/O
            return ReturnType::ERROR;
        }
        return ReturnType::OK;
    }

    const Sample<N>& last_sample() const { return last_; }
    SatriseStatus last_status() const { return last_status_; }
    const SatriseErrorDetail& last_error() const { return last_error_; }
    const Controller& controller() const { return ctrl_; }

private:
    void write_effort(const std::array<double, N>& u) {
        for (std::size_t i = 0; i < N; ++i) *io_.effort[i] = u[i];
    }

    const InertiaModel<N>& model_;
    const Reference<N>& reference_;
    Interfaces io_;
    Controller ctrl_;
    Sample<N> last_;
    SatriseStatus last_status_ = SATRISE_STATUS_OK;
    SatriseErrorDetail last_error_{};
};

}  // namespace satrise

#endif  // SATRISE_CONTROLLER_HPP
