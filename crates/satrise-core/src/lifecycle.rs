//! The bookkeeping of the [`Mode`] state machine shared by [`SatRise`](crate::SatRise) and the
//! baselines: the mode, the latched fault and the zero torque that is the safe output.

use nalgebra::allocator::Allocator;
use nalgebra::{Const, DefaultAllocator, Dim, OVector, RealField};

use crate::controller::Mode;
use crate::error::Error;

/// Mode, latched fault and the zero torque output while not running.
#[derive(Debug, Clone)]
pub(crate) struct Latch<T: RealField + Copy, D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    mode: Mode,
    fault: Option<Error>,
    zero: OVector<T, D>,
}

impl<T: RealField + Copy, D: Dim> Latch<T, D>
where
    DefaultAllocator: Allocator<D>,
{
    /// [`Mode::Idle`], no fault, a zero torque of `dim` joints.
    pub(crate) fn new(dim: D) -> Self {
        Self {
            mode: Mode::Idle,
            fault: None,
            zero: OVector::zeros_generic(dim, Const::<1>),
        }
    }

    /// [`Error::Faulted`] while faulted.
    pub(crate) fn guard(&self) -> Result<(), Error> {
        if self.mode == Mode::Faulted {
            Err(Error::Faulted)
        } else {
            Ok(())
        }
    }

    /// Passes `result` through; an error latches [`Mode::Faulted`] with that error.
    pub(crate) fn latch<R>(&mut self, result: Result<R, Error>) -> Result<R, Error> {
        if let Err(e) = result {
            self.mode = Mode::Faulted;
            self.fault = Some(e);
        }
        result
    }

    /// Enters [`Mode::Running`] (after a successful update).
    pub(crate) fn running(&mut self) {
        self.mode = Mode::Running;
    }

    /// Back to [`Mode::Idle`], clearing any fault.
    pub(crate) fn reset(&mut self) {
        self.mode = Mode::Idle;
        self.fault = None;
    }

    /// `u` while running, zero when idle or faulted (the safe output).
    pub(crate) fn torque<'a>(&'a self, u: &'a OVector<T, D>) -> &'a OVector<T, D> {
        if self.mode == Mode::Running {
            u
        } else {
            &self.zero
        }
    }

    /// The current mode.
    pub(crate) fn mode(&self) -> Mode {
        self.mode
    }

    /// The error that faulted the controller, if faulted.
    pub(crate) fn fault(&self) -> Option<Error> {
        self.fault
    }
}
