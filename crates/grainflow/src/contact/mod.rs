//! Contact laws of the soft-sphere engine.
//!
//! A [`ContactLaw`] is composed of a normal part ([`NormalModel`]) and a tangential part
//! ([`TangentialModel`]) after MercuryDPM's species and LAMMPS's granular sub-models. Each
//! part is a pure function of the contact's kinematics and of its own history; the normal
//! part returns what the tangential part needs ([`NormalForce`]), so no part reads what
//! another wrote behind its back. Physical parameters (moduli, restitution) are turned into
//! per-material-pair coefficients once, by [`spec`], when a scenario is built.
//!
//! Sign conventions (chapter §25.5.1): the unit normal n̂ points from sphere a to sphere b;
//! the overlap α is positive in contact and α̇ positive while the spheres approach; the
//! returned forces act on b (a receives the opposite).
//!
//! # Contact history
//! Each model that remembers something between steps owns a named history type that says
//! what it stores: [`WaltonBraunHistory`] (eq. 25.11: peak overlap and force, residual
//! overlap), [`CoulombHistory`] (the spring's displacement), [`MindlinHistory`] (eq. 25.14:
//! the tangential force and the normal force it was set at), [`WaltonHistory`] (the
//! incremental-slip force, turning point T*, normal force and loading direction). A law
//! takes `&mut` its own type ([`NormalLaw::History`], [`TangentialLaw::History`]).
//!
//! Per contact these live in one fixed-size `Copy` value, [`ContactHistory`]: a slot for the
//! normal part ([`NormalHistory`]) and one for the tangential part ([`TangentialHistory`]),
//! each as large as the largest history of its part, from which a model's type is loaded
//! and into which it is stored ([`StoredIn`]) by the dispatch of [`NormalModel`] and
//! [`TangentialModel`]. The slots are union-like rather than enums over the model
//! histories because the pair's law already says which model a contact follows: a tag in
//! every contact would repeat it, cost 8 bytes per part (an enum of the normal histories
//! has no spare bits to hide its tag in) and a check per contact and step, and leave a
//! "wrong variant" case with no meaning to handle. The all-zero slot of a new contact loads
//! as every model's `Default`.
//!
//! # Adding a model
//! Take [`normal::linear`] as the worked example: a parameter struct with its doc comment as
//! the tutorial, an implementation of [`normal::NormalLaw`], a variant in [`NormalModel`],
//! a variant in [`spec::NormalSpec`] that validates its parameters, and tests against the
//! closed-form result.

pub mod normal;
pub mod spec;
pub mod tangential;

use glam::DVec3;
use serde::{Deserialize, Serialize};

pub use normal::{NormalForce, NormalLaw, NormalModel, WaltonBraunHistory};
pub use tangential::{
    CoulombHistory, MindlinHistory, TangentialLaw, TangentialModel, WaltonHistory,
};

/// The state of a contact at one instant, as the force laws see it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactKinematics {
    /// Overlap α = R_a + R_b − |x_b − x_a| (> 0 in contact).
    pub overlap: f64,
    /// Overlap rate α̇ = −v_rel · n̂, positive while approaching.
    pub overlap_rate: f64,
    /// Unit normal from a to b.
    pub normal: DVec3,
    /// Tangential part of the relative surface velocity of b with respect to a.
    pub slip_velocity: DVec3,
    /// Relative angular velocity ω_b − ω_a of the pair (−ω_a for a wall), for rolling and
    /// twisting resistance laws.
    pub relative_spin: DVec3,
    /// Effective radius R* = R_a R_b / (R_a + R_b) (R_a for a wall).
    pub radius: f64,
    /// Effective mass m* = m_a m_b / (m_a + m_b) (m_a for a wall).
    pub mass: f64,
    /// Time step, for laws that integrate a displacement.
    pub dt: f64,
}

/// A model's own history type, kept in the per-contact slot `S` ([`NormalHistory`] or
/// [`TangentialHistory`]).
///
/// `load` of the all-zero slot of a new contact is the model's `Default`; `store` writes the
/// model's fields back. Models without memory use `()`.
pub trait StoredIn<S>: Copy + Default {
    /// Reads the model's history from the slot.
    fn load(slot: &S) -> Self;
    /// Writes the model's history into the slot.
    fn store(self, slot: &mut S);
}

impl<S> StoredIn<S> for () {
    #[inline(always)]
    fn load(_: &S) {}
    #[inline(always)]
    fn store(self, _: &mut S) {}
}

/// Runs `update` on the history `H` kept in `slot` and stores the result back.
#[inline(always)]
fn with_history<S, H: StoredIn<S>, R>(slot: &mut S, update: impl FnOnce(&mut H) -> R) -> R {
    let mut history = H::load(slot);
    let result = update(&mut history);
    history.store(slot);
    result
}

/// Slot of a contact's normal-model history: three scalars, read and written only through
/// the history type of the pair's normal model ([`normal::WaltonBraunHistory`]; the other
/// normal models remember nothing).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct NormalHistory {
    scalars: [f64; 3],
}

/// Slot of a contact's tangential-model history: a vector, two scalars and a flag, read and
/// written only through the history type of the pair's tangential model
/// ([`tangential::CoulombHistory`], [`tangential::MindlinHistory`],
/// [`tangential::WaltonHistory`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TangentialHistory {
    vector: DVec3,
    scalars: [f64; 2],
    flag: bool,
}

/// Everything a contact remembers between steps: one fixed-size `Copy` value, so the soft
/// engine keeps a plain `Vec` of them beside its neighbour list.
///
/// The meaning of the stored numbers belongs to the pair's law: read them with the history
/// type of its models, e.g. `history.tangential::<CoulombHistory>().displacement`. Reading
/// them as another model's type gives that model's view of foreign numbers (see the
/// module documentation for why the slots carry no tag).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ContactHistory {
    normal: NormalHistory,
    tangential: TangentialHistory,
}

impl ContactHistory {
    /// The normal model's history, as the model whose history type is `H` keeps it.
    pub fn normal<H: StoredIn<NormalHistory>>(&self) -> H {
        H::load(&self.normal)
    }

    /// The tangential model's history, as the model whose history type is `H` keeps it.
    pub fn tangential<H: StoredIn<TangentialHistory>>(&self) -> H {
        H::load(&self.tangential)
    }

    /// Whether every stored number is finite (a restored checkpoint is checked with it).
    pub(crate) fn is_finite(&self) -> bool {
        let t = &self.tangential;
        self.normal.scalars.iter().all(|x| x.is_finite())
            && t.vector.is_finite()
            && t.scalars.iter().all(|x| x.is_finite())
    }
}

/// The force on b of one contact, split into its parts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactForce {
    /// Normal force magnitude N ≥ 0 (acts along n̂ on b).
    pub normal: f64,
    /// Tangential force on b (perpendicular to n̂).
    pub tangential: DVec3,
    /// Couple on b about the contact point, a receiving the opposite (rolling and twisting
    /// resistance); `None` for laws that exert none, which is every current law. The force
    /// loop adds it only when present, so those laws keep exactly the torques of their
    /// lever arms (adding a zero couple would turn a −0.0 torque component into +0.0).
    pub torque: Option<DVec3>,
}

impl ContactForce {
    /// Total force on b, N n̂ + T.
    pub fn total(&self, normal: DVec3) -> DVec3 {
        self.normal * normal + self.tangential
    }
}

/// A contact law for one pair of materials: normal part plus tangential part.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContactLaw {
    /// Normal force model.
    pub normal: NormalModel,
    /// Tangential (friction) model.
    pub tangential: TangentialModel,
}

impl ContactLaw {
    /// Evaluates the law for one contact, updating its history.
    #[inline]
    pub fn force(&self, k: &ContactKinematics, history: &mut ContactHistory) -> ContactForce {
        let n = self.normal.force(k, &mut history.normal);
        let t = self.tangential.force(k, &n, &mut history.tangential);
        ContactForce {
            normal: n.force,
            tangential: t,
            torque: self.tangential.couple(k),
        }
    }

    /// Elastic energy stored in a contact (normal plus tangential springs).
    pub fn elastic_energy(&self, k: &ContactKinematics, history: &ContactHistory) -> f64 {
        self.normal.elastic_energy(k, &history.normal)
            + self.tangential.elastic_energy(k, &history.tangential)
    }
}

/// A value for every pair of materials (symmetric), indexed by material number: the
/// contact law of the soft engine (the default `L`), or the collision operator of the hard
/// engine.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairTable<L = ContactLaw> {
    materials: usize,
    laws: Vec<L>,
}

impl<L: Clone> PairTable<L> {
    /// A table for `materials` materials with `law` for every pair.
    pub fn uniform(materials: usize, law: L) -> Self {
        PairTable {
            materials,
            laws: vec![law; materials * materials],
        }
    }

    /// Sets the law of the pair (a, b) and (b, a).
    pub fn set(&mut self, a: u16, b: u16, law: L) {
        let (a, b) = (a as usize, b as usize);
        self.laws[a * self.materials + b] = law.clone();
        self.laws[b * self.materials + a] = law;
    }

    /// The law of the pair (a, b).
    #[inline]
    pub fn get(&self, a: u16, b: u16) -> &L {
        &self.laws[a as usize * self.materials + b as usize]
    }

    /// Number of materials.
    pub fn materials(&self) -> usize {
        self.materials
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contact_history_stays_one_small_copy_value() {
        // The union of the former per-field history (3 + 3 + 2 scalars and a flag).
        assert!(std::mem::size_of::<ContactHistory>() <= 72);
    }

    #[test]
    fn a_new_contact_loads_as_every_models_default() {
        let h = ContactHistory::default();
        assert_eq!(
            h.normal::<WaltonBraunHistory>(),
            WaltonBraunHistory::default()
        );
        assert_eq!(h.tangential::<CoulombHistory>(), CoulombHistory::default());
        assert_eq!(h.tangential::<MindlinHistory>(), MindlinHistory::default());
        assert_eq!(h.tangential::<WaltonHistory>(), WaltonHistory::default());
    }

    #[test]
    fn each_history_reads_back_what_it_stored() {
        let mut h = ContactHistory::default();
        let walton = WaltonHistory {
            force: DVec3::new(1.0, -2.0, 3.0),
            turning_force: -0.5,
            normal_force: 4.0,
            unloading: true,
        };
        walton.store(&mut h.tangential);
        assert_eq!(h.tangential::<WaltonHistory>(), walton);
        let mindlin = MindlinHistory {
            force: DVec3::new(0.0, 5.0, -1.0),
            normal_force: 2.5,
        };
        mindlin.store(&mut h.tangential);
        assert_eq!(h.tangential::<MindlinHistory>(), mindlin);
        let normal = WaltonBraunHistory {
            max_overlap: 1e-3,
            max_force: 7.0,
            residual_overlap: 4e-4,
        };
        normal.store(&mut h.normal);
        assert_eq!(h.normal::<WaltonBraunHistory>(), normal);
    }
}
