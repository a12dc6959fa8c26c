//! Every controller can move to and be shared with another thread (a control task, an
//! interrupt handler's owner): `SatRise` and the baselines are `Send + Sync` for fixed sizes
//! in `f32` and `f64` and, with `alloc`, for runtime sizes.

use nalgebra::{Const, Dyn};
use satrise_core::{ComputedTorque, Gains, PdFeedforward, Rise, SSatRise, SatRise, SaturatedPd};

const fn send_sync<T: Send + Sync>() {}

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
