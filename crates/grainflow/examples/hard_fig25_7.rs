//! Data for Fig. 25-7 (β against v_n/v_s) and Fig. 25-8 (recoil tangent −v_s'/v_n'
//! against incidence tangent v_s/v_n) from Walton's operator, written as CSV:
//! `cargo run --release -p grainflow --example hard_fig25_7 -- [OUT_DIR]`
//! (defaults: e = 0.9, μ = 0.3, β0 = 0.35, Drake's value quoted in §25.5.2).

use std::io::Write;

use glam::DVec3;
use grainflow::hard::operator::{apply, Beta0, Body, Contact, Operator};

fn main() -> std::io::Result<()> {
    let out = std::path::PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| ".".into()));
    std::fs::create_dir_all(&out)?;
    let (e, mu, beta0) = (0.9, 0.3, 0.35);
    let op = Operator::Walton {
        e,
        mu,
        beta0: Beta0::Constant(beta0),
    };
    let mut f7 = std::fs::File::create(out.join("fig25_7_beta.csv"))?;
    let mut f8 = std::fs::File::create(out.join("fig25_8_recoil.csv"))?;
    writeln!(f7, "vn_over_vs,beta,branch")?;
    writeln!(f8, "tan_incidence,tan_recoil,branch")?;
    for k in 1..=400 {
        // Equal spheres, b at rest, a approaching along x with tangential speed along y.
        let ratio = 0.005 * k as f64; // |v_n| / |v_s|
        let a = Body::sphere(DVec3::new(ratio, 1.0, 0.0), DVec3::ZERO, 1.0, 0.5);
        let b = Body::sphere(DVec3::ZERO, DVec3::ZERO, 1.0, 0.5);
        let c = Contact::new(&a, &b, DVec3::X);
        let (e, beta) = op.coefficients(&c);
        let branch = if beta < beta0 { "sliding" } else { "rolling" };
        writeln!(f7, "{ratio},{beta},{branch}")?;
        let (mut a2, mut b2) = (a, b);
        apply(&mut a2, &mut b2, DVec3::X, c.impulse(e, beta));
        let after = Contact::new(&a2, &b2, DVec3::X);
        let ks = c.v_s.normalize();
        writeln!(
            f8,
            "{},{},{branch}",
            1.0 / ratio,
            after.v_s.dot(ks) / after.v_n
        )?;
    }
    eprintln!(
        "wrote {}/fig25_7_beta.csv and fig25_8_recoil.csv",
        out.display()
    );
    Ok(())
}
