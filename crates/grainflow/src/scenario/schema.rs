//! The scenario file as written: serde types, one per table, unknown keys refused.
//!
//! These types only say what a file may contain; ranges and cross-references (material
//! names, boxes, time steps) are checked when the scenario is built. Every key is
//! documented in `docs/scenario-format.md`.

use super::diameter::DiameterSpec;
use super::velocity::VelocitySpec;
use crate::contact::spec::ContactSpec;
use crate::hard::config::HardConfig;
use crate::material::Material;
use glam::DVec3;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// A whole scenario file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ScenarioSpec {
    /// `[run]`: engine, time step, length, seed.
    pub run: RunSpec,
    /// `[output]`: what is written and how often.
    #[serde(default)]
    pub output: OutputSpec,
    /// `[domain]`: the box, its boundaries and the body force.
    pub domain: DomainSpec,
    /// `[[materials]]`: sphere and wall materials.
    pub materials: Vec<Material>,
    /// `[[interactions]]`: contact laws of material pairs.
    #[serde(default)]
    pub interactions: Vec<InteractionSpec>,
    /// `[[particles]]`: the sets of spheres, built in order.
    pub particles: Vec<ParticleSetSpec>,
    /// `[[walls]]`: walls besides the box's face planes.
    #[serde(default)]
    pub walls: Vec<WallSpec>,
    /// `[hard]`: settings of the event-driven engine.
    #[serde(default)]
    pub hard: HardConfig,
    /// `[[sources]]`: regions that insert spheres at a rate (soft engine only).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sources: Vec<SourceSpec>,
    /// `[[sinks]]`: regions that remove the spheres whose centres enter them (soft engine
    /// only).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sinks: Vec<SinkSpec>,
}

/// The engine that advances the scenario.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum EngineKind {
    /// Time-driven soft-sphere DEM.
    Soft,
    /// Event-driven hard spheres.
    Hard,
}

impl EngineKind {
    /// Whether the engine advances in time steps: the soft engine does, the event-driven
    /// engine has none, so `steps` and the `…_every` keys are for the soft engine only.
    pub fn has_steps(self) -> bool {
        self == EngineKind::Soft
    }
}

/// `[run]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    /// Which engine runs the scenario.
    pub engine: EngineKind,
    /// Time step (soft engine): a number, or `"auto"` for a fiftieth of the shortest
    /// contact time ([`TimestepSpec`]).
    pub timestep: Option<TimestepSpec>,
    /// Run length in steps (soft engine only); exclusive with `time`.
    pub steps: Option<u64>,
    /// Run length in simulated time; exclusive with `steps`.
    pub time: Option<f64>,
    /// Accept a time step above a tenth of the shortest contact time.
    #[serde(default)]
    pub force_timestep: bool,
    /// Verlet skin (absolute length); default a tenth of the largest diameter.
    pub skin: Option<f64>,
    /// Seed of every random choice in the build.
    #[serde(default)]
    pub seed: u64,
    /// `until_steady = { average_time = … }`: stop once the detected steady part spans
    /// this much simulated time (`steps`/`time` is then the longest the run may go).
    pub until_steady: Option<UntilSteadySpec>,
    /// The process grid `[px, py, pz]` of a soft run on several processes (docs/mpi.md);
    /// chosen from the box when absent.
    pub ranks: Option<[usize; 3]>,
}

/// `[run] timestep`: a fixed step, or a name (only `"auto"` is valid, checked when built).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(untagged)]
pub enum TimestepSpec {
    /// A fixed time step.
    Fixed(f64),
    /// `"auto"`: chosen from the shortest contact time (the event engine needs none).
    Named(String),
}

/// `[run] until_steady`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct UntilSteadySpec {
    /// Simulated time the steady part must span before the run stops (> 0).
    pub average_time: f64,
}

/// `[output]`. Each output has a `…_every` (steps) and a `…_interval` (time) key; give at
/// most one of the two.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Thermo line every so many steps (0 = off).
    pub thermo_every: Option<u64>,
    /// Thermo line every so much time (0 = off).
    pub thermo_interval: Option<f64>,
    /// Snapshot every so many steps (0 = off).
    pub snapshot_every: Option<u64>,
    /// Snapshot every so much time (0 = off).
    pub snapshot_interval: Option<f64>,
    /// Checkpoint every so many steps (0 = only at the end).
    pub checkpoint_every: Option<u64>,
    /// Checkpoint every so much time (0 = only at the end).
    pub checkpoint_interval: Option<f64>,
    /// Checkpoint every so many seconds of wall-clock time (default 300; 0 = off), so a
    /// killed run loses at most that much work. Taken at the end of a chunk of work, it
    /// never changes where the engine stops, hence never the results.
    pub checkpoint_wall_seconds: Option<f64>,
    /// Snapshot formats.
    pub formats: Option<Vec<SnapshotFormat>>,
    /// Soft engine: measure the stress every so many steps and give each thermo row (and
    /// the summary) the mean since the last row (0 = the row's instant only).
    pub sample_every: Option<u64>,
    /// `[output.profile]`: coarse-grained profiles along an axis (measure::profile).
    pub profile: Option<ProfileSpec>,
}

/// `[output.profile]`: slabs along `axis`, a frame every `every` steps or `interval` of
/// time (default: with each thermo row), averaged into `profile.csv` at the end.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ProfileSpec {
    /// "x", "y" or "z": a profile of `bins` slabs along it; exclusive with `grid`.
    pub axis: Option<ProfileAxis>,
    /// Number of slabs along `axis` (≥ 1).
    pub bins: Option<u64>,
    /// Cells along x, y and z (each ≥ 1; at most `PROFILE_CELLS` in all): a grid of
    /// boxes instead of slabs; exclusive with `axis` and `bins`.
    pub grid: Option<[u64; 3]>,
    /// A frame every so many steps.
    pub every: Option<u64>,
    /// A frame every so much time.
    pub interval: Option<f64>,
}

/// An axis of the box.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum ProfileAxis {
    /// x.
    X,
    /// y.
    Y,
    /// z.
    Z,
}

/// A snapshot file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SnapshotFormat {
    /// VTK XML poly data (`.vtp` with a `.pvd` series), for ParaView.
    Vtk,
    /// LAMMPS dump text, for OVITO.
    Dump,
    /// The contact network as LAMMPS local dump text (`contacts.*.lammpstrj`).
    Contacts,
    /// VTK as [`SnapshotFormat::Vtk`], the arrays appended raw binary.
    #[serde(rename = "vtk-binary")]
    VtkBinary,
}

/// `[domain]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DomainSpec {
    /// Lower corner of the box.
    #[schemars(with = "[f64; 3]")]
    pub lo: DVec3,
    /// Upper corner of the box.
    #[schemars(with = "[f64; 3]")]
    pub hi: DVec3,
    /// Which axes wrap around; the others are closed by plane walls.
    #[serde(default)]
    pub periodic: [bool; 3],
    /// Gravitational acceleration.
    #[serde(default)]
    #[schemars(with = "[f64; 3]")]
    pub gravity: DVec3,
    /// Material of the walls (required when an axis is closed).
    pub wall_material: Option<String>,
    /// `[domain.shear]`: simple shear through Lees–Edwards images.
    pub shear: Option<ShearSpec>,
}

/// `[domain.shear]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ShearSpec {
    /// Shear rate γ̇ (flow along x, gradient along y).
    pub rate: f64,
}

/// One `[[interactions]]` entry: a contact law for one pair, or the default.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct InteractionSpec {
    /// The pair of material names; absent for the default of every pair not listed.
    pub materials: Option<[String; 2]>,
    /// Normal part.
    pub normal: crate::contact::spec::NormalSpec,
    /// Tangential part (default: none).
    #[serde(default)]
    pub tangential: crate::contact::spec::TangentialSpec,
}

impl InteractionSpec {
    /// The contact specification of this entry.
    pub fn contact(&self) -> ContactSpec {
        ContactSpec {
            normal: self.normal.clone(),
            tangential: self.tangential.clone(),
        }
    }
}

/// An axis-aligned box `lo ≤ x ≤ hi`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Region {
    /// Lower corner.
    #[schemars(with = "[f64; 3]")]
    pub lo: DVec3,
    /// Upper corner.
    #[schemars(with = "[f64; 3]")]
    pub hi: DVec3,
}

/// A lattice type.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum LatticeKind {
    /// Simple cubic, one sphere per cell.
    Sc,
    /// Face-centred cubic, four spheres per cell.
    Fcc,
}

/// One `[[particles]]` set: its `kind` names the variant, the other keys are the
/// variant's fields.
///
/// Read through [`ParticleSetSpec::deserialize`] rather than serde's internally tagged
/// form, which buffers the table and so loses the key path of an error inside it: a
/// wrong type at `particles[1].spheres[0].pos` is reported there, not at `particles[1]`.
#[derive(Clone, Debug, PartialEq, Serialize, schemars::JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ParticleSetSpec {
    /// Spheres of one diameter on a lattice filling a region.
    Lattice(LatticeSet),
    /// Spheres at random, non-overlapping positions in a region.
    Random(RandomSet),
    /// Spheres given one by one.
    List(ListSet),
    /// Spheres read from a LAMMPS data file of `atom_style sphere` (`io::lammps_data`);
    /// velocities are taken as they are, without the shear's streaming profile.
    LammpsData(LammpsDataSet),
    /// Spheres read from a frame of a LAMMPS dump (`io::dump_reader`); velocities are
    /// taken as they are.
    LammpsDump(LammpsDumpSet),
    /// Spheres read from a CSV table (`io::csv_particles`); velocities are taken as
    /// they are, without the shear's streaming profile.
    Csv(CsvSet),
}

/// Spheres of one diameter on a lattice filling a region (`kind = "lattice"`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LatticeSet {
    /// Lattice type.
    pub lattice: LatticeKind,
    /// Region to fill (default: the box).
    pub region: Option<Region>,
    /// Cell edge; exclusive with `solid_fraction`.
    pub spacing: Option<f64>,
    /// Solid fraction that sets the cell edge; exclusive with `spacing`.
    pub solid_fraction: Option<f64>,
    /// Sphere diameter.
    pub diameter: f64,
    /// Material name.
    pub material: String,
    /// Initial velocities (default: at rest).
    #[serde(default)]
    pub velocity: VelocitySpec,
    /// Frozen spheres (soft engine only): glued where placed, of infinite mass.
    #[serde(default)]
    pub fixed: bool,
    /// A prescribed rigid motion that carries the frozen set (default: none, glued).
    pub motion: Option<SetMotion>,
}

/// Spheres at random, non-overlapping positions in a region (`kind = "random"`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RandomSet {
    /// Number of spheres.
    pub count: u64,
    /// Region of the centres (default: the box).
    pub region: Option<Region>,
    /// Diameter: a number or a distribution.
    pub diameter: DiameterSpec,
    /// Material name.
    pub material: String,
    /// Initial velocities (default: at rest).
    #[serde(default)]
    pub velocity: VelocitySpec,
    /// Frozen spheres (soft engine only): glued where placed, of infinite mass.
    #[serde(default)]
    pub fixed: bool,
    /// A prescribed rigid motion that carries the frozen set (default: none, glued).
    pub motion: Option<SetMotion>,
}

/// `motion` of a frozen particle set: the rigid motion that carries its spheres, as a
/// wall's (docs/boundaries.md, "Carried frozen spheres").
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SetMotion {
    /// Translational velocity u (default none).
    #[serde(default)]
    #[schemars(with = "[f64; 3]")]
    pub velocity: DVec3,
    /// Angular velocity ω (default none).
    #[serde(default)]
    #[schemars(with = "[f64; 3]")]
    pub angular_velocity: DVec3,
    /// A point of the rotation axis at time 0 (default: the centroid of the set's centres).
    #[schemars(with = "Option<[f64; 3]>")]
    pub pivot: Option<DVec3>,
}

/// Spheres given one by one (`kind = "list"`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ListSet {
    /// Material name.
    pub material: String,
    /// The spheres.
    pub spheres: Vec<SphereSpec>,
    /// Frozen spheres (soft engine only): glued where given, of infinite mass.
    #[serde(default)]
    pub fixed: bool,
    /// A prescribed rigid motion that carries the frozen set (default: none, glued).
    pub motion: Option<SetMotion>,
}

/// Spheres read from a LAMMPS data file of `atom_style sphere` (`io::lammps_data`);
/// velocities are taken as they are, without the shear's streaming profile (`kind = "lammps_data"`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LammpsDataSet {
    /// The data file, relative to the scenario file.
    pub file: String,
    /// Material names of the atom types: type 1 is `types[0]`, and so on.
    pub types: Vec<String>,
    /// Frozen spheres (soft engine only): glued where given, of infinite mass.
    #[serde(default)]
    pub fixed: bool,
    /// A prescribed rigid motion that carries the frozen set (default: none, glued).
    pub motion: Option<SetMotion>,
    /// Accept spheres that overlap (a soft run's state, whose contacts overlap).
    #[serde(default)]
    pub allow_overlaps: bool,
}

/// Spheres read from one frame of a LAMMPS text dump (`io::dump_reader`); velocities are
/// taken as they are, without the shear's streaming profile (`kind = "lammps_dump"`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LammpsDumpSet {
    /// The dump file, relative to the scenario file.
    pub file: String,
    /// Material names of the atom types: type 1 is `types[0]`, and so on.
    pub types: Vec<String>,
    /// The time step of the frame to read; the file's last frame when absent.
    pub timestep: Option<u64>,
    /// Frozen spheres (soft engine only): glued where given, of infinite mass.
    #[serde(default)]
    pub fixed: bool,
    /// A prescribed rigid motion that carries the frozen set (default: none, glued).
    pub motion: Option<SetMotion>,
    /// Accept spheres that overlap (a soft run's state, whose contacts overlap).
    #[serde(default)]
    pub allow_overlaps: bool,
}

/// Spheres read from a CSV table (`io::csv_particles`); velocities are taken as
/// they are, without the shear's streaming profile (`kind = "csv"`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CsvSet {
    /// The CSV file, relative to the scenario file.
    pub file: String,
    /// Material name of every sphere; exclusive with a `material` column.
    pub material: Option<String>,
    /// Frozen spheres (soft engine only): glued where given, of infinite mass.
    #[serde(default)]
    pub fixed: bool,
    /// A prescribed rigid motion that carries the frozen set (default: none, glued).
    pub motion: Option<SetMotion>,
    /// Accept spheres that overlap (a soft run's state, whose contacts overlap).
    #[serde(default)]
    pub allow_overlaps: bool,
}

impl<'de> Deserialize<'de> for ParticleSetSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let mut table = toml::Table::deserialize(d)?;
        let kind = match table.remove("kind") {
            Some(toml::Value::String(kind)) => kind,
            Some(other) => {
                return Err(D::Error::custom(format!(
                    "in `kind`: invalid type: {}, expected a string",
                    other.type_str()
                )))
            }
            None => return Err(D::Error::missing_field("kind")),
        };
        let rest = toml::Value::Table(table);
        match kind.as_str() {
            "lattice" => set(rest, ParticleSetSpec::Lattice),
            "random" => set(rest, ParticleSetSpec::Random),
            "list" => set(rest, ParticleSetSpec::List),
            "lammps_data" => set(rest, ParticleSetSpec::LammpsData),
            "lammps_dump" => set(rest, ParticleSetSpec::LammpsDump),
            "csv" => set(rest, ParticleSetSpec::Csv),
            other => Err(D::Error::custom(format!(
                "in `kind`: {}",
                D::Error::unknown_variant(
                    other,
                    &[
                        "lattice",
                        "random",
                        "list",
                        "lammps_data",
                        "lammps_dump",
                        "csv"
                    ]
                )
            ))),
        }
    }
}

/// The set of one kind in `table` (the set without its `kind`), an error inside it
/// prefixed "in `key.path`: " (its path within the set), which
/// `toml_file` appends to the set's own path.
fn set<T: serde::de::DeserializeOwned, E: serde::de::Error>(
    table: toml::Value,
    variant: fn(T) -> ParticleSetSpec,
) -> Result<ParticleSetSpec, E> {
    serde_path_to_error::deserialize(table)
        .map(variant)
        .map_err(|e| {
            let path = e.path().to_string();
            let message = e.into_inner().message().to_string();
            E::custom(if path == "." {
                message
            } else {
                format!("in `{path}`: {message}")
            })
        })
}

/// One sphere of a `kind = "list"` set.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SphereSpec {
    /// Centre.
    #[schemars(with = "[f64; 3]")]
    pub pos: DVec3,
    /// Velocity (default: zero).
    #[serde(default)]
    #[schemars(with = "[f64; 3]")]
    pub vel: DVec3,
    /// Angular velocity (default: zero).
    #[serde(default)]
    #[schemars(with = "[f64; 3]")]
    pub omega: DVec3,
    /// Diameter.
    pub diameter: f64,
}

/// A wall type of `[[walls]]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum WallKind {
    /// An infinite plane: `point`, `normal`.
    Plane,
    /// A finite plane: `centre`, `normal`, `edge`, `half_lengths`.
    Rectangle,
    /// A cylinder's lateral surface: `point`, `axis`, `radius`, `extent`, `inside`.
    Cylinder,
    /// A frustum's inner surface: `point`, `axis`, `radii`, `extent`.
    Cone,
    /// Triangles from an STL file: `file`, `scale`, `translate` (soft engine only).
    Mesh,
}

/// One `[[walls]]` entry. The geometry keys a type takes are listed at [`WallKind`]; the
/// others must be absent (checked when built).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    /// Wall type.
    #[serde(rename = "type")]
    pub kind: WallKind,
    /// Prefix of the wall's load columns in thermo.csv (default `wallK`, K its index here).
    pub name: Option<String>,
    /// Material name.
    pub material: String,
    /// A point of the plane, or of the cylinder's or cone's axis.
    #[schemars(with = "Option<[f64; 3]>")]
    pub point: Option<DVec3>,
    /// Normal of a plane (pointing to the spheres' side) or rectangle.
    #[schemars(with = "Option<[f64; 3]>")]
    pub normal: Option<DVec3>,
    /// Centre of a rectangle.
    #[schemars(with = "Option<[f64; 3]>")]
    pub centre: Option<DVec3>,
    /// In-plane direction of a rectangle's first pair of edges.
    #[schemars(with = "Option<[f64; 3]>")]
    pub edge: Option<DVec3>,
    /// Half-lengths of a rectangle along `edge` and along `normal × edge`.
    pub half_lengths: Option<[f64; 2]>,
    /// Axis direction of a cylinder or cone.
    #[schemars(with = "Option<[f64; 3]>")]
    pub axis: Option<DVec3>,
    /// Radius of a cylinder.
    pub radius: Option<f64>,
    /// Radii of a cone at the two ends of its `extent`.
    pub radii: Option<[f64; 2]>,
    /// Axial coordinates of the ends, measured from `point` along `axis` (cylinder:
    /// optional, infinite without; cone: required).
    pub extent: Option<[f64; 2]>,
    /// Cylinder: spheres inside (default `true`) or outside.
    pub inside: Option<bool>,
    /// Mesh: the STL file (ASCII or binary), relative to the scenario file.
    pub file: Option<PathBuf>,
    /// Mesh: factor on the file's coordinates (default 1), applied before `translate`.
    pub scale: Option<f64>,
    /// Mesh: shift added to the scaled coordinates (default none).
    #[schemars(with = "Option<[f64; 3]>")]
    pub translate: Option<DVec3>,
    /// Translational velocity of the wall (default at rest).
    #[serde(default)]
    #[schemars(with = "[f64; 3]")]
    pub velocity: DVec3,
    /// Angular velocity of the wall (default none).
    #[serde(default)]
    #[schemars(with = "[f64; 3]")]
    pub angular_velocity: DVec3,
    /// A point of the rotation axis, and the point the wall's torque is reported about
    /// (default: `point`, a rectangle's `centre`, or the centroid of a mesh's vertices).
    #[schemars(with = "Option<[f64; 3]>")]
    pub pivot: Option<DVec3>,
}

/// A cylindrical region: the points within `radius` of the axis through `point` along
/// `axis`, between the axial coordinates `extent` measured from `point`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CylinderRegion {
    /// A point of the axis.
    #[schemars(with = "[f64; 3]")]
    pub point: DVec3,
    /// Axis direction (normalised when built).
    #[schemars(with = "[f64; 3]")]
    pub axis: DVec3,
    /// Radius.
    pub radius: f64,
    /// Axial coordinates of the two ends, measured from `point` along `axis`.
    pub extent: [f64; 2],
}

/// One `[[sources]]` entry: spheres inserted into a region at a rate. Give exactly one of
/// `region` and `cylinder`, and exactly one of `rate` and `mass_rate`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SourceSpec {
    /// Prefix of the source's thermo columns (default `sourceK`, K its index here).
    pub name: Option<String>,
    /// A box region the inserted spheres lie in, whole.
    pub region: Option<Region>,
    /// A cylindrical region the inserted spheres lie in, whole.
    pub cylinder: Option<CylinderRegion>,
    /// Spheres per unit time.
    pub rate: Option<f64>,
    /// Mass per unit time.
    pub mass_rate: Option<f64>,
    /// Diameter: a number or a distribution (as a `[[particles]]` set's).
    pub diameter: DiameterSpec,
    /// Material name.
    pub material: String,
    /// Velocity of every inserted sphere (default at rest).
    #[serde(default)]
    #[schemars(with = "[f64; 3]")]
    pub velocity: DVec3,
    /// Stop after inserting this many spheres (default: never).
    pub total: Option<u64>,
    /// Simulated time between insertions (default 100 time steps).
    pub interval: Option<f64>,
}

/// One `[[sinks]]` entry: spheres whose centres lie in a region are removed. Give exactly
/// one of `region` and `cylinder`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SinkSpec {
    /// Prefix of the sink's thermo columns (default `sinkK`, K its index here).
    pub name: Option<String>,
    /// A box region.
    pub region: Option<Region>,
    /// A cylindrical region.
    pub cylinder: Option<CylinderRegion>,
    /// Simulated time between removals (default 100 time steps).
    pub interval: Option<f64>,
}
