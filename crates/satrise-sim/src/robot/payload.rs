//! Payloads: rigid bodies attached to a named link and merged into that link's body, and
//! inertia scale factors per body, applied to a loaded [`Model`] (what a robot picks up, or
//! a model that over- or underestimates the real one).
//!
//! [`Model::with_payloads`] returns a new model whose body holding the link carries the
//! payload's inertia too (parallel-axis theorem, as the URDF loader merges welded links), the
//! same as Pinocchio's `model.inertias[joint] += frame.placement.act(payload)` on the link's
//! frame (tested to 1e-12 relative on example-robot-data's Panda).

use nalgebra::{Matrix3, Vector3};

use super::model::Model;
use super::spatial::Inertia;
use super::urdf_loader::{MAX_INERTIA, MAX_LENGTH, MAX_MASS};

/// A rigid payload attached to a link: mass, centre of mass in the link frame, rotational
/// inertia about the centre of mass in the link's axes (zero: a point mass).
#[derive(Clone, Debug, PartialEq)]
pub struct Payload {
    /// The URDF link it is attached to (any link moved by an actuated joint, including links
    /// welded to one, e.g. a flange or a hand).
    pub link: String,
    /// Mass (kg), finite and `>= 0`.
    pub mass: f64,
    /// Centre of mass in the link frame (m).
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass, link axes (kg m^2), symmetric positive
    /// semidefinite.
    pub inertia: Matrix3<f64>,
}

impl Payload {
    /// A point mass `mass` at `com` in `link`'s frame.
    pub fn point_mass(link: impl Into<String>, mass: f64, com: [f64; 3]) -> Self {
        Self {
            link: link.into(),
            mass,
            com: Vector3::from(com),
            inertia: Matrix3::zeros(),
        }
    }

    /// A rigid body with rotational inertia `[ixx, ixy, ixz, iyy, iyz, izz]` (URDF order)
    /// about its centre of mass `com`.
    pub fn rigid_body(
        link: impl Into<String>,
        mass: f64,
        com: [f64; 3],
        inertia: [f64; 6],
    ) -> Self {
        let [xx, xy, xz, yy, yz, zz] = inertia;
        Self {
            link: link.into(),
            mass,
            com: Vector3::from(com),
            inertia: Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz),
        }
    }
}

/// Why a payload or a scale factor was refused; each names the link and the value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PayloadError {
    /// No link of that name in the model's URDF.
    #[error("link \"{link}\" is not in the robot (links: {known})")]
    UnknownLink {
        /// The link asked for.
        link: String,
        /// The links there are, comma-separated.
        known: String,
    },
    /// The link is welded to the fixed base: nothing a joint moves would carry the payload.
    #[error("link \"{link}\" is welded to the fixed base: a payload there moves with no joint")]
    OnFixedBase {
        /// The link.
        link: String,
    },
    /// Mass negative, non-finite or above [`MAX_MASS`].
    #[error("mass = {mass} must be finite, >= 0 and <= {max:e} kg", max = MAX_MASS)]
    Mass {
        /// The mass.
        mass: f64,
    },
    /// A centre-of-mass coordinate non-finite or beyond [`MAX_LENGTH`].
    #[error("com = {com:?} must be finite with |com_i| <= {max:e} m", max = MAX_LENGTH)]
    Com {
        /// The centre of mass.
        com: [f64; 3],
    },
    /// The inertia tensor is non-finite, too large, asymmetric or not positive semidefinite.
    #[error(
        "inertia [ixx ixy ixz iyy iyz izz] = {inertia:?} must be finite, |entries| <= \
         {max:e} kg m^2 and positive semidefinite",
        max = MAX_INERTIA
    )]
    Inertia {
        /// The tensor, URDF order.
        inertia: [f64; 6],
    },
    /// A scale factor non-finite or not positive.
    #[error("inertia scale {scale} of link \"{link}\" must be finite and > 0")]
    Scale {
        /// The link (`"*"` for every body).
        link: String,
        /// The factor.
        scale: f64,
    },
}

fn urdf_order(m: &Matrix3<f64>) -> [f64; 6] {
    [
        m[(0, 0)],
        m[(0, 1)],
        m[(0, 2)],
        m[(1, 1)],
        m[(1, 2)],
        m[(2, 2)],
    ]
}

fn positive_semidefinite(m: &Matrix3<f64>) -> bool {
    let tol = 1e-12 * m.abs().max().max(f64::MIN_POSITIVE);
    let sym = (m - m.transpose()).abs().max() <= tol;
    sym && m.symmetric_eigenvalues().iter().all(|l| *l >= -tol)
}

impl Payload {
    /// Checks the numbers (not the link).
    ///
    /// # Errors
    /// [`PayloadError::Mass`], [`PayloadError::Com`] or [`PayloadError::Inertia`].
    pub fn check(&self) -> Result<(), PayloadError> {
        if !(self.mass.is_finite() && (0.0..=MAX_MASS).contains(&self.mass)) {
            return Err(PayloadError::Mass { mass: self.mass });
        }
        if !self
            .com
            .iter()
            .all(|c| c.is_finite() && c.abs() <= MAX_LENGTH)
        {
            return Err(PayloadError::Com {
                com: [self.com.x, self.com.y, self.com.z],
            });
        }
        let i = &self.inertia;
        if !(i.iter().all(|x| x.is_finite() && x.abs() <= MAX_INERTIA) && positive_semidefinite(i))
        {
            return Err(PayloadError::Inertia {
                inertia: urdf_order(i),
            });
        }
        Ok(())
    }
}

impl Model {
    /// Every URDF link of the model: its name, the body holding it (`None`: welded to the
    /// fixed base) and its placement in that body's joint frame.
    pub fn link_frames(&self) -> &[(String, Option<usize>, super::spatial::Se3)] {
        &self.link_frames
    }

    /// The body holding `link` and the link's placement in that body's frame.
    fn link_in_body(&self, link: &str) -> Result<(usize, super::spatial::Se3), PayloadError> {
        match self.link_frames.iter().find(|(name, _, _)| name == link) {
            Some((_, Some(b), at)) => Ok((*b, *at)),
            Some((_, None, _)) => Err(PayloadError::OnFixedBase {
                link: link.to_owned(),
            }),
            None => Err(PayloadError::UnknownLink {
                link: link.to_owned(),
                known: self
                    .link_frames
                    .iter()
                    .map(|(n, _, _)| n.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            }),
        }
    }

    /// This model with `payloads` merged into the bodies holding their links.
    ///
    /// # Errors
    /// [`PayloadError`] naming the first bad payload (unknown link, link on the fixed base,
    /// bad mass, centre of mass or inertia).
    pub fn with_payloads(&self, payloads: &[Payload]) -> Result<Model, PayloadError> {
        let mut m = self.clone();
        for p in payloads {
            p.check()?;
            let (b, at) = m.link_in_body(&p.link)?;
            let body = Inertia {
                mass: p.mass,
                com: p.com,
                rotational: p.inertia,
            }
            .transformed(&at);
            if let Some(acc) = m.inertias.get_mut(b) {
                *acc = acc.combined(&body);
            }
        }
        Ok(m)
    }

    /// This model with the inertia (mass and rotational inertia, centre of mass kept) of the
    /// body holding each named link multiplied by its factor; `"*"` scales every body. A body
    /// named twice (two of its links, or a link and `"*"`) gets the product.
    ///
    /// # Errors
    /// [`PayloadError::Scale`] for a factor that is not finite and `> 0`, or the link errors
    /// of [`Model::with_payloads`].
    pub fn with_inertia_scales(&self, scales: &[(String, f64)]) -> Result<Model, PayloadError> {
        let mut m = self.clone();
        for (link, s) in scales {
            if !(s.is_finite() && *s > 0.0) {
                return Err(PayloadError::Scale {
                    link: link.clone(),
                    scale: *s,
                });
            }
            let scale = |i: &mut Inertia| {
                i.mass *= s;
                i.rotational *= *s;
            };
            if link == "*" {
                m.inertias.iter_mut().for_each(scale);
            } else {
                let (b, _) = m.link_in_body(link)?;
                if let Some(i) = m.inertias.get_mut(b) {
                    scale(i);
                }
            }
        }
        Ok(m)
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used, reason = "tests")]
    use super::*;
    use crate::robot::{Data, ModelOptions, crba, synthetic::serial_arm_urdf};
    use nalgebra::DVector;

    fn arm() -> Model {
        Model::from_urdf_str(&serial_arm_urdf(3), &ModelOptions::default()).unwrap()
    }

    #[test]
    fn a_zero_payload_changes_nothing_and_a_mass_raises_m() {
        let m = arm();
        let last = m.link_frames().last().unwrap().0.clone();
        let same = m
            .with_payloads(&[Payload::point_mass(&last, 0.0, [0.0; 3])])
            .unwrap();
        assert_eq!(same.inertias(), m.inertias());
        let heavy = m
            .with_payloads(&[Payload::point_mass(&last, 2.0, [0.1, 0.0, 0.0])])
            .unwrap();
        let q = DVector::from_element(3, 0.3);
        let (mut d0, mut d1) = (Data::new(&m), Data::new(&heavy));
        crba(&m, &mut d0, &q).unwrap();
        crba(&heavy, &mut d1, &q).unwrap();
        let diff = &d1.mass_matrix().clone() - d0.mass_matrix();
        assert!(diff.symmetric_eigenvalues().iter().all(|l| *l >= -1e-12));
        assert!(diff.trace() > 0.0);
    }

    #[test]
    fn bad_payloads_name_what_is_wrong() {
        let m = arm();
        let e = m
            .with_payloads(&[Payload::point_mass("nope", 1.0, [0.0; 3])])
            .unwrap_err();
        assert!(
            e.to_string().contains("link \"nope\" is not in the robot"),
            "{e}"
        );
        let base = m.root_link().to_owned();
        let e = m
            .with_payloads(&[Payload::point_mass(&base, 1.0, [0.0; 3])])
            .unwrap_err();
        assert!(matches!(e, PayloadError::OnFixedBase { .. }), "{e}");
        let last = m.link_frames().last().unwrap().0.clone();
        for bad in [
            Payload::point_mass(&last, -1.0, [0.0; 3]),
            Payload::point_mass(&last, f64::NAN, [0.0; 3]),
            Payload::point_mass(&last, 1.0, [f64::INFINITY, 0.0, 0.0]),
            Payload::rigid_body(&last, 1.0, [0.0; 3], [-1.0, 0.0, 0.0, 1.0, 0.0, 1.0]),
        ] {
            assert!(m.with_payloads(&[bad]).is_err());
        }
        let e = m.with_inertia_scales(&[("*".into(), 0.0)]).unwrap_err();
        assert!(e.to_string().contains("must be finite and > 0"), "{e}");
    }

    #[test]
    fn scaling_every_body_scales_m() {
        let m = arm();
        let s = m.with_inertia_scales(&[("*".into(), 2.5)]).unwrap();
        let q = DVector::from_element(3, -0.7);
        let (mut d0, mut d1) = (Data::new(&m), Data::new(&s));
        crba(&m, &mut d0, &q).unwrap();
        crba(&s, &mut d1, &q).unwrap();
        let want = d0.mass_matrix() * 2.5;
        assert!((d1.mass_matrix() - &want).abs().max() <= 1e-12 * want.abs().max());
    }
}
