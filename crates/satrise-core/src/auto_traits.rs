//! What rustdoc shows under "Auto Trait Implementations" for the nalgebra-generic types.
//!
//! Every public type generic over `T: RealField` and `D: Dim` stores
//! `<DefaultAllocator as Allocator<..>>::Buffer<T>` (nalgebra's `OVector`/`OMatrix`). Rustdoc
//! (1.95) cannot synthesise an auto-trait impl through that generic associated type and lists
//! `!Send`, `!Sync`, `!Unpin`, `!UnwindSafe`, `!RefUnwindSafe` (and `!Freeze`) for them, although
//! the compiler proves all of them for every allocator nalgebra has (`ArrayStorage<T, R, C>` for
//! `Const`, `VecStorage<T, R, C>` for `Dyn`) because `RealField: Send + Sync`.
//!
//! This module is compiled only by rustdoc (`cfg(doc)`): it states those impls so the
//! documentation shows what holds. Real builds use the compiler's own auto-trait impls, and
//! `tests/controllers_are_send_and_sync.rs` asserts every impl stated here on concrete sizes
//! (`Const<N>` and `Dyn`, `f32` and `f64`), so a field that broke one would fail that test.
//! `Freeze` is unstable and cannot be stated, so rustdoc still lists `!Freeze`.

use core::marker::Unpin;
use core::panic::{RefUnwindSafe, UnwindSafe};

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, RealField};

use crate::{
    Authors2014, Authors2014Gains, Authors2014Signals, BaselineSample, ComputedTorque,
    ComputedTorqueSignals, Design, Gains, PdFeedforward, PdGains, PdSignals, Rise, RiseSignals,
    Sample, SatRise, SaturatedPd, Signals, State,
};

/// `unsafe impl Send/Sync` and `impl Unpin/UnwindSafe/RefUnwindSafe` for `$ty<T, D>` under the
/// type's own bounds (`DefaultAllocator: Allocator<D>` and, where given, `Allocator<D, D>`).
macro_rules! state_auto_traits {
    ($bounds:tt $($ty:ident),+) => {$( state_auto_traits!(@one $ty $bounds); )+};
    (@one $ty:ident [$($bound:tt)+]) => {
        // SAFETY: doc-only; restates the compiler's auto impl (see the module docs).
        unsafe impl<T: RealField + Copy, D: Dim> Send for $ty<T, D> where DefaultAllocator: $($bound)+ {}
        // SAFETY: as above.
        unsafe impl<T: RealField + Copy, D: Dim> Sync for $ty<T, D> where DefaultAllocator: $($bound)+ {}
        impl<T: RealField + Copy, D: Dim> Unpin for $ty<T, D> where DefaultAllocator: $($bound)+ {}
        impl<T: RealField + Copy, D: Dim> UnwindSafe for $ty<T, D> where DefaultAllocator: $($bound)+ {}
        impl<T: RealField + Copy, D: Dim> RefUnwindSafe for $ty<T, D> where DefaultAllocator: $($bound)+ {}
    };
}

state_auto_traits!(
    [Allocator<D>]
    Authors2014Gains, Authors2014Signals, ComputedTorqueSignals, Design, Gains, PdGains,
    PdSignals, RiseSignals, Signals, State
);
state_auto_traits!(
    [Allocator<D> + Allocator<D, D>]
    SatRise, Authors2014, ComputedTorque, PdFeedforward, SaturatedPd, Rise
);

/// The borrowed samples: shared references to `T`-valued vectors and matrices.
macro_rules! state_auto_traits_borrowed {
    ($($ty:ident),+) => {$(
        // SAFETY: doc-only; restates the compiler's auto impl (see the module docs).
        unsafe impl<T: RealField + Copy, D: Dim> Send for $ty<'_, T, D> where DefaultAllocator: Allocator<D> + Allocator<D, D> {}
        // SAFETY: as above.
        unsafe impl<T: RealField + Copy, D: Dim> Sync for $ty<'_, T, D> where DefaultAllocator: Allocator<D> + Allocator<D, D> {}
        impl<T: RealField + Copy, D: Dim> UnwindSafe for $ty<'_, T, D> where DefaultAllocator: Allocator<D> + Allocator<D, D> {}
        impl<T: RealField + Copy, D: Dim> RefUnwindSafe for $ty<'_, T, D> where DefaultAllocator: Allocator<D> + Allocator<D, D> {}
    )+};
}

state_auto_traits_borrowed!(Sample, BaselineSample);
