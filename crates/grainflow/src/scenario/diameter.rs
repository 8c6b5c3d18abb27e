//! Sphere diameters of a random set: a number, or a distribution to sample from.
//!
//! ```toml
//! diameter = 1e-3                                                     # all equal
//! diameter = { distribution = "uniform", min = 1e-3, max = 1.4e-3 }
//! diameter = { distribution = "lognormal", median = 1.2e-3, sigma = 0.1, min = 1e-3, max = 1.5e-3 }
//! diameter = { distribution = "discrete", values = [1e-3, 1.4e-3], weights = [3, 1] }
//! ```

use crate::error::{check_range, InvalidParameter, Range};
use rand::Rng;
use rand_distr::{Distribution, LogNormal, WeightedIndex};
use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde::{Deserialize, Serialize};
use std::fmt;

/// Attempts at drawing a lognormal diameter inside its bounds before giving up.
const LOGNORMAL_TRIES: usize = 10_000;

/// A diameter distribution, as written.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(tag = "distribution", rename_all = "snake_case", deny_unknown_fields)]
pub enum DiameterDistribution {
    /// Uniform in [min, max].
    Uniform {
        /// Smallest diameter.
        min: f64,
        /// Largest diameter.
        max: f64,
    },
    /// ln d normal with median `median` and standard deviation `sigma`, optionally cut to
    /// [min, max] (by redrawing).
    Lognormal {
        /// Median diameter.
        median: f64,
        /// Standard deviation of ln d.
        sigma: f64,
        /// Smallest diameter kept (default: none).
        min: Option<f64>,
        /// Largest diameter kept (default: none).
        max: Option<f64>,
    },
    /// A few diameters with relative weights (default: equal).
    Discrete {
        /// The diameters.
        values: Vec<f64>,
        /// Their relative frequencies.
        weights: Option<Vec<f64>>,
    },
}

/// A diameter: one number for all spheres, or a distribution.
#[derive(Clone, Debug, PartialEq, Serialize, schemars::JsonSchema)]
#[serde(untagged)]
pub enum DiameterSpec {
    /// Every sphere has this diameter.
    Fixed(f64),
    /// Diameters drawn independently from a distribution.
    Distributed(DiameterDistribution),
}

impl<'de> Deserialize<'de> for DiameterSpec {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = DiameterSpec;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number or a table with a `distribution` key")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<DiameterSpec, E> {
                Ok(DiameterSpec::Fixed(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<DiameterSpec, E> {
                Ok(DiameterSpec::Fixed(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<DiameterSpec, E> {
                Ok(DiameterSpec::Fixed(v as f64))
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<DiameterSpec, A::Error> {
                DiameterDistribution::deserialize(de::value::MapAccessDeserializer::new(map))
                    .map(DiameterSpec::Distributed)
            }
        }
        deserializer.deserialize_any(V)
    }
}

/// A validated diameter distribution, ready to sample.
#[derive(Clone, Debug)]
pub(crate) enum DiameterSampler {
    /// One value.
    Fixed(f64),
    /// Uniform in [min, max].
    Uniform(f64, f64),
    /// Lognormal cut to [min, max].
    Lognormal {
        /// The uncut distribution.
        dist: LogNormal<f64>,
        /// Its largest expected value, median × e^{3σ}.
        tail: f64,
        /// Smallest diameter kept.
        min: f64,
        /// Largest diameter kept.
        max: f64,
    },
    /// Weighted choice among values.
    Discrete(Vec<f64>, WeightedIndex<f64>),
}

fn positive(key: &str, v: f64) -> Result<f64, InvalidParameter> {
    check_range(key, v, Range::Positive)
}

fn ordered(min: f64, max: f64) -> Result<(), InvalidParameter> {
    if max < min {
        return Err(InvalidParameter::new(
            "max",
            max,
            format!("must be ≥ `min` = {min}"),
        ));
    }
    Ok(())
}

impl DiameterSpec {
    /// Checks the parameters (keys relative to this value) and returns a sampler.
    pub(crate) fn sampler(&self) -> Result<DiameterSampler, InvalidParameter> {
        use DiameterDistribution as D;
        Ok(match self {
            DiameterSpec::Fixed(d) => DiameterSampler::Fixed(positive("", *d)?),
            DiameterSpec::Distributed(D::Uniform { min, max }) => {
                positive("min", *min)?;
                positive("max", *max)?;
                ordered(*min, *max)?;
                DiameterSampler::Uniform(*min, *max)
            }
            DiameterSpec::Distributed(D::Lognormal {
                median,
                sigma,
                min,
                max,
            }) => {
                positive("median", *median)?;
                check_range("sigma", *sigma, Range::NonNegative)?;
                let lo = min.map_or(Ok(0.0), |v| positive("min", v))?;
                let hi = max.map_or(Ok(f64::INFINITY), |v| positive("max", v))?;
                ordered(lo, hi)?;
                let dist = LogNormal::new(median.ln(), *sigma)
                    .map_err(|e| InvalidParameter::new("sigma", sigma, e.to_string()))?;
                DiameterSampler::Lognormal {
                    dist,
                    tail: median * (3.0 * sigma).exp(),
                    min: lo,
                    max: hi,
                }
            }
            DiameterSpec::Distributed(D::Discrete { values, weights }) => {
                if values.is_empty() {
                    return Err(InvalidParameter::new(
                        "values",
                        "[]",
                        "must list at least one diameter",
                    ));
                }
                for (i, v) in values.iter().enumerate() {
                    positive(&format!("values[{i}]"), *v)?;
                }
                let weights = weights.clone().unwrap_or_else(|| vec![1.0; values.len()]);
                if weights.len() != values.len() {
                    return Err(InvalidParameter::new(
                        "weights",
                        format!("{} entries", weights.len()),
                        format!("must have one weight per value ({})", values.len()),
                    ));
                }
                for (i, w) in weights.iter().enumerate() {
                    check_range(&format!("weights[{i}]"), *w, Range::NonNegative)?;
                }
                let index = WeightedIndex::new(&weights).map_err(|e| {
                    InvalidParameter::new("weights", format!("{weights:?}"), e.to_string())
                })?;
                DiameterSampler::Discrete(values.clone(), index)
            }
        })
    }
}

impl DiameterSampler {
    /// The largest diameter to expect: the upper bound, or e^{3σ} times the median of an
    /// uncut lognormal.
    pub fn nominal_max(&self) -> f64 {
        match self {
            DiameterSampler::Fixed(d) => *d,
            DiameterSampler::Uniform(_, hi) => *hi,
            DiameterSampler::Lognormal { tail, max, .. } => tail.min(*max),
            DiameterSampler::Discrete(values, _) => values.iter().copied().fold(0.0, f64::max),
        }
    }

    /// Draws one diameter, or `None` when a cut lognormal keeps missing its bounds.
    pub fn sample(&self, rng: &mut impl Rng) -> Option<f64> {
        match self {
            DiameterSampler::Fixed(d) => Some(*d),
            DiameterSampler::Uniform(lo, hi) => Some(if hi > lo {
                rng.gen_range(*lo..=*hi)
            } else {
                *lo
            }),
            DiameterSampler::Lognormal { dist, min, max, .. } => (0..LOGNORMAL_TRIES)
                .map(|_| dist.sample(rng))
                .find(|d| (*min..=*max).contains(d)),
            DiameterSampler::Discrete(values, index) => Some(values[index.sample(rng)]),
        }
    }
}
