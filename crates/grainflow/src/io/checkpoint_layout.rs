//! The checkpoint layout is pinned: the serde format of the checkpointed state
//! ([`crate::run::RunState`]) is traced, rendered deterministically and hashed, and the
//! hash is recorded together with the [`FORMAT_VERSION`] it belongs to. Changing a
//! serialised type without bumping the version fails here.

use crate::boundary::Wall;
use crate::contact::normal::linear::Damping;
use crate::contact::normal::Unloading;
use crate::contact::{NormalModel, TangentialModel};
use crate::hard::calendar::EventKind;
use crate::hard::config::{CollapseKind, OperatorKind};
use crate::hard::operator::{Beta0, Operator};
use crate::io::checkpoint::{fingerprint, FORMAT_VERSION};
use crate::run::RunState;
use crate::simulation::{EngineState, Rate, Sampling, Shape, Sizes};
use serde_reflection::{Samples, Tracer, TracerConfig};

/// The format version and the layout hash it was recorded with.
const RECORDED: (u32, u64) = (12, 0x8768aab9d97c5881);

/// The registry of every container type reachable from `RunState`, as JSON text: a
/// `BTreeMap` from type name to format (field names, their order and types, enum variants
/// with their indices), so the rendering does not depend on tracing order.
///
/// Tracing a type explores every variant of that type's own enum, but only the first of
/// the enums nested in it, so each nested enum is traced by itself first; `registry()`
/// names any that is missing here.
fn layout() -> String {
    let mut tracer = Tracer::new(TracerConfig::default());
    let samples = Samples::new();
    tracer.trace_type::<EngineState>(&samples).unwrap();
    tracer.trace_type::<Sampling>(&samples).unwrap();
    tracer.trace_type::<NormalModel>(&samples).unwrap();
    tracer.trace_type::<Damping>(&samples).unwrap();
    tracer.trace_type::<Unloading>(&samples).unwrap();
    tracer.trace_type::<TangentialModel>(&samples).unwrap();
    tracer.trace_type::<Wall>(&samples).unwrap();
    tracer.trace_type::<EventKind>(&samples).unwrap();
    tracer.trace_type::<Operator>(&samples).unwrap();
    tracer.trace_type::<Beta0>(&samples).unwrap();
    tracer.trace_type::<OperatorKind>(&samples).unwrap();
    tracer.trace_type::<CollapseKind>(&samples).unwrap();
    tracer.trace_type::<Shape>(&samples).unwrap();
    tracer.trace_type::<Rate>(&samples).unwrap();
    tracer.trace_type::<Sizes>(&samples).unwrap();
    tracer.trace_type::<RunState>(&samples).unwrap();
    let registry = tracer
        .registry()
        .expect("every enum in RunState is traced above");
    serde_json::to_string_pretty(&registry).expect("the registry renders as JSON")
}

#[test]
fn checkpoint_layout_matches_its_format_version() {
    let layout = layout();
    let hash = fingerprint(&layout);
    assert!(
        RECORDED == (FORMAT_VERSION, hash),
        "the serialised layout of the checkpointed state changed: RECORDED is ({}, {:#018x}), \
         now FORMAT_VERSION = {FORMAT_VERSION} and the layout hash is {hash:#018x}. Bump \
         FORMAT_VERSION in io/checkpoint.rs (if not done yet) and set RECORDED here to \
         (FORMAT_VERSION, {hash:#018x}).\nLayout:\n{layout}",
        RECORDED.0,
        RECORDED.1,
    );
}
