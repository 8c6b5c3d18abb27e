//! The `[run]` and `[output]` tables, checked and in the form the engines use.

use super::schema::{EngineKind, OutputSpec, RunSpec, SnapshotFormat, TimestepSpec};
use crate::error::{check_range, InvalidParameter, Range};
use crate::io::number::Exact;

/// How long a run lasts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RunLength {
    /// A number of time steps (soft engine).
    Steps(u64),
    /// A span of simulated time.
    Time(f64),
}

/// `[run]`, checked.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSettings {
    /// Which engine runs the scenario.
    pub engine: EngineKind,
    /// Time step of the soft engine (0 for the hard engine, which has none).
    pub timestep: f64,
    /// Run length.
    pub length: RunLength,
    /// The time step was accepted above a tenth of the shortest contact time.
    pub force_timestep: bool,
    /// Verlet skin (absolute length).
    pub skin: f64,
    /// Seed of every random choice.
    pub seed: u64,
    /// Stop once the detected steady part spans this much simulated time (the run length
    /// is then a maximum); `None`: run the full length.
    pub until_steady: Option<f64>,
    /// The process grid of a run on several processes, each count ≥ 1; `None`: chosen
    /// from the box.
    pub ranks: Option<[usize; 3]>,
}

impl RunSettings {
    /// Number of steps of a soft run: `steps`, or `time / timestep` rounded up.
    pub fn steps(&self) -> u64 {
        match self.length {
            RunLength::Steps(n) => n,
            RunLength::Time(t) => (t / self.timestep - 1e-9).ceil().max(1.0) as u64,
        }
    }

    /// Simulated time at the end of the run.
    pub fn end_time(&self) -> f64 {
        match self.length {
            RunLength::Steps(n) => n as f64 * self.timestep,
            RunLength::Time(t) => t,
        }
    }
}

/// How often an output is written.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Interval {
    /// Never (for checkpoints: only at the end of the run).
    Off,
    /// Every so many steps (soft engine).
    Steps(u64),
    /// Every so much simulated time.
    Time(f64),
}

impl Interval {
    /// The simulated time between outputs for time step `dt` (`None`: never).
    pub fn time(self, dt: f64) -> Option<f64> {
        match self {
            Interval::Off => None,
            Interval::Steps(n) => Some(n as f64 * dt),
            Interval::Time(t) => Some(t),
        }
    }
}

/// `[output]`, checked.
#[derive(Clone, Debug, PartialEq)]
pub struct OutputSettings {
    /// Thermo lines (`thermo.csv`); default every 100 steps (soft) or 1/100 of the run (hard).
    pub thermo_every: Interval,
    /// Snapshots; default off.
    pub snapshot_every: Interval,
    /// Checkpoints besides the final one; default none.
    pub checkpoint_every: Interval,
    /// Wall-clock seconds between checkpoints besides those above (0 = none); default
    /// [`DEFAULT_CHECKPOINT_WALL_SECONDS`].
    pub checkpoint_wall_seconds: f64,
    /// Snapshot formats; default VTK and dump.
    pub formats: Vec<SnapshotFormat>,
    /// Steps between the soft engine's stress samples averaged into each thermo row
    /// (0: the row's instant only).
    pub sample_every: u64,
    /// Coarse-grained profiles (`[output.profile]`); default none.
    pub profile: Option<ProfileSettings>,
}

/// `[output.profile]`, checked.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProfileSettings {
    /// The cells.
    pub cells: ProfileCells,
    /// When a frame is taken.
    pub every: Interval,
}

/// The cells of a profile.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProfileCells {
    /// `bins` slabs along `axis` (0, 1, 2 for x, y, z).
    Along {
        /// The axis.
        axis: usize,
        /// Number of slabs.
        bins: usize,
    },
    /// A grid of `[nx, ny, nz]` boxes.
    Grid([usize; 3]),
}

/// The most cells a profile may have: each frame keeps 23 numbers per cell in memory
/// until the end of the run.
pub const PROFILE_CELLS: u64 = 100_000;

/// Wall-clock seconds between checkpoints when `[output] checkpoint_wall_seconds` is not
/// given: a `kill -9` then loses at most five minutes of work.
pub const DEFAULT_CHECKPOINT_WALL_SECONDS: f64 = 300.0;

/// Thermo interval when `[output]` gives none.
const DEFAULT_THERMO_STEPS: u64 = 100;

impl RunSpec {
    /// Checks the table (keys relative to `[run]`); `max_diameter` sets the default skin and
    /// `automatic_timestep` gives the soft engine's step for `timestep = "auto"`.
    pub fn settings(
        &self,
        max_diameter: f64,
        automatic_timestep: impl FnOnce() -> Result<f64, InvalidParameter>,
    ) -> Result<RunSettings, InvalidParameter> {
        let timestep = self.timestep(automatic_timestep)?;
        let length = match (self.steps, self.time) {
            (Some(n), None) if !self.engine.has_steps() => {
                return Err(no_steps("steps", n, "give `time`"))
            }
            (Some(0), None) => return Err(InvalidParameter::new("steps", 0, "must be ≥ 1")),
            (Some(n), None) => RunLength::Steps(n),
            (None, Some(t)) => {
                let t = check_range("time", t, Range::Positive)?;
                if self.engine.has_steps() && timestep > 0.0 && t < timestep {
                    return Err(InvalidParameter::new(
                        "time",
                        Exact(t),
                        format!(
                            "must be at least one time step ({}): a shorter run takes no step",
                            Exact(timestep)
                        ),
                    ));
                }
                RunLength::Time(t)
            }
            (Some(n), Some(_)) => {
                return Err(InvalidParameter::new(
                    "steps",
                    n,
                    "give exactly one of `steps` and `time`, not both",
                ))
            }
            (None, None) => {
                return Err(InvalidParameter::new(
                    "steps",
                    "(missing)",
                    "give exactly one of `steps` and `time`",
                ))
            }
        };
        let skin = match self.skin {
            Some(s) => check_range("skin", s, Range::NonNegative)?,
            None => 0.1 * max_diameter,
        };
        let until_steady = match self.until_steady {
            None => None,
            Some(u) => {
                let t = check_range("until_steady.average_time", u.average_time, Range::Positive)?;
                let longest = match length {
                    RunLength::Steps(n) => n as f64 * timestep,
                    RunLength::Time(t) => t,
                };
                if t >= longest {
                    return Err(InvalidParameter::new(
                        "until_steady.average_time",
                        t,
                        format!("must be shorter than the longest run allowed ({longest}, from `steps`/`time`)"),
                    ));
                }
                Some(t)
            }
        };
        if let Some(grid) = self.ranks {
            if grid.contains(&0) || !self.engine.has_steps() {
                return Err(InvalidParameter::new(
                    "ranks",
                    format!("{grid:?}"),
                    "[px, py, pz], each ≥ 1, for the soft engine (the event-driven engine runs on one process)",
                ));
            }
        }
        Ok(RunSettings {
            ranks: self.ranks,
            engine: self.engine,
            timestep,
            length,
            force_timestep: self.force_timestep,
            skin,
            seed: self.seed,
            until_steady,
        })
    }

    /// `timestep`: a number or `"auto"` for the soft engine, which needs one; `"auto"` or
    /// nothing for the event-driven engine, which has none (0).
    fn timestep(
        &self,
        automatic_timestep: impl FnOnce() -> Result<f64, InvalidParameter>,
    ) -> Result<f64, InvalidParameter> {
        match (self.engine, &self.timestep) {
            (_, Some(TimestepSpec::Named(name))) if name != "auto" => Err(InvalidParameter::new(
                "timestep",
                format!("\"{name}\""),
                "a number > 0 or \"auto\"",
            )),
            (EngineKind::Soft, Some(TimestepSpec::Fixed(dt))) => {
                check_range("timestep", *dt, Range::Positive)
            }
            (EngineKind::Soft, Some(TimestepSpec::Named(_))) => automatic_timestep(),
            (EngineKind::Soft, None) => Err(InvalidParameter::new(
                "timestep",
                "(missing)",
                "the soft engine needs a time step > 0 or \"auto\"",
            )),
            (EngineKind::Hard, Some(TimestepSpec::Fixed(dt))) => Err(InvalidParameter::new(
                "timestep",
                *dt,
                "only for the soft engine; the event-driven engine has no time step",
            )),
            (EngineKind::Hard, _) => Ok(0.0),
        }
    }
}

/// The error for a count of steps `n` given to `key` of a run without steps.
fn no_steps(key: &str, n: u64, instead: &str) -> InvalidParameter {
    InvalidParameter::new(
        key,
        n,
        format!("the event-driven engine has no steps: {instead}"),
    )
}

/// The most outputs of one kind (thermo rows, snapshots, checkpoints, hard-engine stress
/// samples) a run may ask for (docs/limits.md).
pub const MAX_OUTPUTS: u64 = 10_000_000;

/// Refuses an output interval `t` (at `key`) shorter than the soft engine's time step or
/// giving more than [`MAX_OUTPUTS`] outputs over the run: either would spin without
/// advancing or grow a table without bound.
pub fn check_output_interval(key: &str, t: f64, run: &RunSettings) -> Result<(), InvalidParameter> {
    if run.engine.has_steps() && t < run.timestep {
        return Err(InvalidParameter::new(
            key,
            Exact(t),
            format!(
                "must be at least one time step ({}), or use the `…_every` count of steps",
                Exact(run.timestep)
            ),
        ));
    }
    let outputs = run.end_time() / t;
    if outputs.is_nan() || outputs > MAX_OUTPUTS as f64 {
        return Err(InvalidParameter::new(
            key,
            Exact(t),
            format!(
                "gives {} outputs over the run of {}: at most {MAX_OUTPUTS} are allowed \
                 (docs/limits.md)",
                Exact(outputs.round()),
                Exact(run.end_time())
            ),
        ));
    }
    Ok(())
}

/// One output's `…_every` / `…_interval` pair.
fn interval(
    name: &str,
    every: Option<u64>,
    time: Option<f64>,
    run: &RunSettings,
    default: Interval,
) -> Result<Interval, InvalidParameter> {
    let engine = run.engine;
    match (every, time) {
        (Some(n), Some(_)) => Err(InvalidParameter::new(
            format!("{name}_every"),
            n,
            format!("give at most one of `{name}_every` and `{name}_interval`"),
        )),
        (Some(0), None) => Ok(Interval::Off),
        (Some(n), None) if !engine.has_steps() => Err(no_steps(
            &format!("{name}_every"),
            n,
            &format!("give `{name}_interval`"),
        )),
        (Some(n), None) => Ok(Interval::Steps(n)),
        (None, Some(t)) => {
            let key = format!("{name}_interval");
            let t = check_range(&key, t, Range::NonNegative)?;
            if t == 0.0 {
                return Ok(Interval::Off);
            }
            check_output_interval(&key, t, run)?;
            Ok(Interval::Time(t))
        }
        (None, None) => Ok(default),
    }
}

impl OutputSpec {
    /// Checks the table (keys relative to `[output]`) for a run with settings `run`.
    pub fn settings(&self, run: &RunSettings) -> Result<OutputSettings, InvalidParameter> {
        let thermo_default = match run.engine {
            EngineKind::Soft => Interval::Steps(DEFAULT_THERMO_STEPS),
            EngineKind::Hard => Interval::Time(run.end_time() / DEFAULT_THERMO_STEPS as f64),
        };
        let formats = self
            .formats
            .clone()
            .unwrap_or_else(|| vec![SnapshotFormat::Vtk, SnapshotFormat::Dump]);
        for (i, f) in formats.iter().enumerate() {
            if formats[..i].contains(f) {
                return Err(InvalidParameter::new(
                    format!("formats[{i}]"),
                    format!("{f:?}").to_lowercase(),
                    "is listed twice",
                ));
            }
        }
        if formats.contains(&SnapshotFormat::Vtk) && formats.contains(&SnapshotFormat::VtkBinary) {
            return Err(InvalidParameter::new(
                "formats",
                "[\"vtk\", \"vtk-binary\"]",
                "give one of `vtk` and `vtk-binary`: both write the same snapshot files",
            ));
        }
        let thermo_every = interval(
            "thermo",
            self.thermo_every,
            self.thermo_interval,
            run,
            thermo_default,
        )?;
        if run.until_steady.is_some()
            && run.engine == EngineKind::Soft
            && thermo_every == Interval::Off
        {
            return Err(InvalidParameter::new(
                "thermo_every",
                0,
                "must be on with `run.until_steady`: the soft engine samples the stress with each thermo row",
            ));
        }
        let sample_every = match self.sample_every {
            Some(n) if n > 0 && !run.engine.has_steps() => return Err(InvalidParameter::new(
                "sample_every",
                n,
                "only for the soft engine; the event engine samples every `hard.sample_interval`",
            )),
            n => n.unwrap_or(0),
        };
        let profile = match &self.profile {
            None => None,
            Some(spec) => {
                let cells = match (spec.axis, spec.bins, spec.grid) {
                    (Some(axis), Some(bins), None) => {
                        if bins == 0 || bins > PROFILE_CELLS {
                            return Err(InvalidParameter::new(
                                "profile.bins",
                                bins,
                                format!("must be between 1 and {PROFILE_CELLS}"),
                            ));
                        }
                        ProfileCells::Along {
                            axis: axis as usize,
                            bins: bins as usize,
                        }
                    }
                    (None, None, Some(grid)) => {
                        let cells = grid.iter().try_fold(1u64, |a, &n| a.checked_mul(n));
                        if grid.contains(&0) || cells.is_none_or(|c| c > PROFILE_CELLS) {
                            return Err(InvalidParameter::new(
                                "profile.grid",
                                format!("{grid:?}"),
                                format!("each count ≥ 1 and at most {PROFILE_CELLS} cells in all"),
                            ));
                        }
                        ProfileCells::Grid(grid.map(|n| n as usize))
                    }
                    (_, _, Some(_)) => {
                        return Err(InvalidParameter::new(
                            "profile.grid",
                            "given with axis or bins",
                            "either `axis` and `bins` (slabs) or `grid` (boxes), not both",
                        ))
                    }
                    (None, _, None) => {
                        return Err(InvalidParameter::new(
                            "profile.axis",
                            "(missing)",
                            "\"x\", \"y\" or \"z\" with `bins`, or `grid = [nx, ny, nz]`",
                        ))
                    }
                    (Some(_), None, None) => {
                        return Err(InvalidParameter::new(
                            "profile.bins",
                            "(missing)",
                            "the number of slabs along `axis` (≥ 1)",
                        ))
                    }
                };
                let every = interval("profile.", spec.every, spec.interval, run, thermo_every)
                    .map_err(|e| InvalidParameter {
                        key: e.key.replace("profile._", "profile."),
                        allowed: e.allowed.replace("profile._", "profile."),
                        value: e.value,
                    })?;
                Some(ProfileSettings { cells, every })
            }
        };
        Ok(OutputSettings {
            profile,
            thermo_every,
            sample_every,
            snapshot_every: interval(
                "snapshot",
                self.snapshot_every,
                self.snapshot_interval,
                run,
                Interval::Off,
            )?,
            checkpoint_every: interval(
                "checkpoint",
                self.checkpoint_every,
                self.checkpoint_interval,
                run,
                Interval::Off,
            )?,
            checkpoint_wall_seconds: check_range(
                "checkpoint_wall_seconds",
                self.checkpoint_wall_seconds
                    .unwrap_or(DEFAULT_CHECKPOINT_WALL_SECONDS),
                Range::NonNegative,
            )?,
            formats,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(length: RunLength) -> RunSettings {
        RunSettings {
            engine: EngineKind::Soft,
            timestep: 1e-4,
            length,
            force_timestep: false,
            skin: 0.1,
            ranks: None,
            seed: 0,
            until_steady: None,
        }
    }

    #[test]
    fn time_converts_to_whole_steps_rounded_up() {
        assert_eq!(run(RunLength::Time(0.2)).steps(), 2000);
        assert_eq!(run(RunLength::Time(0.20001)).steps(), 2001);
        assert_eq!(run(RunLength::Steps(7)).steps(), 7);
        assert!((run(RunLength::Steps(2000)).end_time() - 0.2).abs() < 1e-12);
    }

    #[test]
    fn hard_runs_take_time_intervals_only() {
        let spec = OutputSpec {
            snapshot_every: Some(10),
            ..OutputSpec::default()
        };
        let hard = RunSettings {
            engine: EngineKind::Hard,
            timestep: 0.0,
            ..run(RunLength::Time(5.0))
        };
        let e = spec.settings(&hard).unwrap_err();
        assert_eq!(e.key, "snapshot_every");
        let out = OutputSpec::default().settings(&hard).unwrap();
        assert_eq!(out.thermo_every, Interval::Time(0.05));
        assert_eq!(out.checkpoint_every, Interval::Off);
    }
}
