//! The contact models as a file writes them: every new model parses and builds, and
//! parameters out of range are refused with their key, value and allowed range.

use grainflow::contact::normal::{Unloading, WaltonBraun};
use grainflow::contact::spec::ContactSpec;
use grainflow::contact::{ContactLaw, NormalModel, TangentialModel};
use grainflow::error::InvalidParameter;
use grainflow::material::Material;

fn glass() -> Material {
    Material {
        name: "glass".into(),
        density: 2500.0,
        youngs_modulus: Some(7e10),
        poisson_ratio: Some(0.25),
    }
}

fn build(text: &str) -> Result<ContactLaw, InvalidParameter> {
    let spec: ContactSpec = toml::from_str(text).unwrap_or_else(|e| panic!("{text}: {e}"));
    spec.build(&glass(), &glass())
}

#[test]
fn new_models_build_from_their_toml_forms() {
    let law = build(
        r#"normal = { model = "walton_braun", loading = 1e5, unloading_base = 2e5, unloading_slope = 3.0, power = 1.5 }
           tangential = { model = "walton", stiffness = 1e4, friction = 0.3 }"#,
    )
    .unwrap();
    assert_eq!(
        law.normal,
        NormalModel::WaltonBraun(WaltonBraun {
            loading: 1e5,
            unloading: Unloading::ForceDependent {
                base: 2e5,
                slope: 3.0
            },
            power: 1.5
        })
    );
    match law.tangential {
        TangentialModel::Walton(w) => assert!((w.exponent - 1.0 / 3.0).abs() < 1e-15),
        t => panic!("{t:?}"),
    }
    // restitution e sets K2 = K1 e^{−2p}.
    let law =
        build(r#"normal = { model = "walton_braun", loading = 1e5, restitution = 0.5 }"#).unwrap();
    assert_eq!(
        law.normal,
        NormalModel::WaltonBraun(WaltonBraun {
            loading: 1e5,
            unloading: Unloading::Constant(4e5),
            power: 1.0
        })
    );
    let law = build(
        r#"normal = { model = "power_law", stiffness = 1e8, exponent = 1.5, damping = 10, damping_exponent = 1.5 }
           tangential = { model = "mindlin", friction = 0.4 }"#,
    )
    .unwrap();
    match law.tangential {
        // G* = G / (2 (2 − ν)) for two glass spheres, G = E / (2 (1 + ν)).
        TangentialModel::Mindlin(m) => assert!((m.shear_modulus - 2.8e10 / 3.5).abs() < 1.0),
        t => panic!("{t:?}"),
    }
}

#[test]
fn out_of_range_parameters_are_refused_with_key_value_and_range() {
    let cases = [
        (
            r#"normal = { model = "walton_braun", loading = 1e5, unloading = 5e4 }"#,
            "normal.unloading",
            "50000",
            "loading",
        ),
        (
            r#"normal = { model = "walton_braun", loading = 1e5, unloading_base = 9e4, unloading_slope = 1 }"#,
            "normal.unloading_base",
            "90000",
            "≥",
        ),
        (
            r#"normal = { model = "walton_braun", loading = 1e5, unloading_base = 2e5, unloading_slope = -1 }"#,
            "normal.unloading_slope",
            "-1",
            "≥ 0",
        ),
        (
            r#"normal = { model = "walton_braun", loading = 1e5, restitution = 0 }"#,
            "normal.restitution",
            "0",
            "0 < value ≤ 1",
        ),
        (
            r#"normal = { model = "walton_braun", loading = 1e5, restitution = 1.2 }"#,
            "normal.restitution",
            "1.2",
            "0 < value ≤ 1",
        ),
        (
            r#"normal = { model = "walton_braun", loading = 1e5, restitution = 0.5, power = -1 }"#,
            "normal.power",
            "-1",
            "> 0",
        ),
        (
            r#"normal = { model = "walton_braun", loading = 1e5 }"#,
            "normal.unloading",
            "[]",
            "exactly one",
        ),
        (
            r#"normal = { model = "walton_braun", loading = 1e5, unloading = 2e5, restitution = 0.5 }"#,
            "normal.unloading",
            "[unloading, restitution]",
            "exactly one",
        ),
        (
            r#"normal = { model = "power_law", stiffness = 1e5, exponent = -0.5 }"#,
            "normal.exponent",
            "-0.5",
            "> 0",
        ),
        (
            r#"normal = { model = "power_law", stiffness = 1e5, exponent = 1, damping_exponent = -1 }"#,
            "normal.damping_exponent",
            "-1",
            "≥ 0",
        ),
        (
            r#"normal = { model = "power_law", stiffness = 1e5, exponent = 1, damping = -2 }"#,
            "normal.damping",
            "-2",
            "≥ 0",
        ),
        (
            r#"normal = { model = "hertz" }
            tangential = { model = "mindlin", friction = -0.1 }"#,
            "tangential.friction",
            "-0.1",
            "≥ 0",
        ),
        (
            r#"normal = { model = "hertz" }
            tangential = { model = "walton", stiffness = 1e4, friction = 0.3, exponent = 1.5 }"#,
            "tangential.exponent",
            "1.5",
            "0 ≤ value ≤ 1",
        ),
        (
            r#"normal = { model = "hertz" }
            tangential = { model = "walton", stiffness = 1e4, friction = -0.3 }"#,
            "tangential.friction",
            "-0.3",
            "≥ 0",
        ),
        (
            r#"normal = { model = "hertz" }
            tangential = { model = "walton", stiffness = 0, friction = 0.3 }"#,
            "tangential.stiffness",
            "0",
            "> 0",
        ),
    ];
    for (text, key, value, allowed) in cases {
        let err = build(text).expect_err(text);
        println!("{err}");
        assert_eq!(err.key, key, "{text}");
        assert_eq!(err.value, value, "{text}");
        assert!(err.allowed.contains(allowed), "{text}: {}", err.allowed);
    }
}

#[test]
fn mindlin_without_moduli_is_refused() {
    let bare = Material {
        name: "bare".into(),
        density: 1.0,
        youngs_modulus: None,
        poisson_ratio: None,
    };
    let spec: ContactSpec = toml::from_str(
        r#"normal = { model = "linear", stiffness = 1e5 }
           tangential = { model = "mindlin", friction = 0.3 }"#,
    )
    .unwrap();
    let err = spec.build(&bare, &bare).unwrap_err();
    assert_eq!(err.key, "tangential.model");
    assert!(err.allowed.contains("shear_modulus"));
}
