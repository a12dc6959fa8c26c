//! Every controller can move to and be shared with another thread (a control task, an
//! interrupt handler's owner): `SatRise` and the baselines are `Send + Sync` for fixed sizes
//! in `f32` and `f64` and, with `alloc`, for runtime sizes.
//!
//! The crate's docs state these auto-trait impls by hand (`src/auto_traits.rs`, compiled only
//! by rustdoc, which cannot see through nalgebra's allocator), so this test checks every type
//! listed there for `Send + Sync + Unpin + UnwindSafe + RefUnwindSafe` on `Const<N>` and `Dyn`.

use std::panic::{RefUnwindSafe, UnwindSafe};

use nalgebra::{Const, Dyn};
use satrise_core::{
    Authors2014, Authors2014Gains, Authors2014Signals, BaselineSample, ComputedTorque,
    ComputedTorqueSignals, Design, Gains, PdFeedforward, PdGains, PdSignals, Rise, RiseSignals,
    SSatRise, Sample, SatRise, SaturatedPd, Signals, State,
};

const fn send_sync<T: Send + Sync>() {}
const fn auto_traits<T: Send + Sync + Unpin + UnwindSafe + RefUnwindSafe>() {}

#[test]
fn controllers_are_send_and_sync() {
    send_sync::<SatRise<f64, Const<2>>>();
    send_sync::<SatRise<f32, Const<7>>>();
    send_sync::<SSatRise<f32, 1>>();
    send_sync::<SatRise<f64, Dyn>>();
    send_sync::<satrise_core::DSatRise<f32>>();
    send_sync::<Gains<f64, Dyn>>();
    send_sync::<Rise<f64, Const<2>>>();
    send_sync::<PdFeedforward<f32, Const<3>>>();
    send_sync::<SaturatedPd<f64, Dyn>>();
    send_sync::<ComputedTorque<f64, Const<6>>>();
}

macro_rules! check_sizes {
    ($($ty:ident),+) => {$(
        auto_traits::<$ty<f32, Const<3>>>();
        auto_traits::<$ty<f64, Const<7>>>();
        auto_traits::<$ty<f32, Dyn>>();
        auto_traits::<$ty<f64, Dyn>>();
    )+};
}

#[test]
fn every_auto_trait_impl_the_docs_state_holds() {
    check_sizes!(
        Authors2014,
        Authors2014Gains,
        Authors2014Signals,
        ComputedTorque,
        ComputedTorqueSignals,
        Design,
        Gains,
        PdFeedforward,
        PdGains,
        PdSignals,
        Rise,
        RiseSignals,
        SatRise,
        SaturatedPd,
        Signals,
        State
    );
    // The samples borrow: `Send`/`Sync`/unwind-safe, and `Unpin` as every reference is.
    auto_traits::<Sample<'static, f64, Const<7>>>();
    auto_traits::<Sample<'static, f32, Dyn>>();
    auto_traits::<BaselineSample<'static, f64, Const<7>>>();
    auto_traits::<BaselineSample<'static, f32, Dyn>>();
}
