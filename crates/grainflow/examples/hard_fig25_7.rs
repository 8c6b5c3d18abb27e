//! Fig. 25-7 (β against v_n/v_s) and Fig. 25-8 (recoil tangent −v_s'/v_n' against incidence
//! tangent v_s/v_n) from Walton's operator:
//! `cargo run --release -p grainflow --example hard_fig25_7 -- [OUT_DIR]` writes
//! `fig25_7_beta.csv`, `fig25_8_recoil.csv` and the figures `fig25_7_beta.png`,
//! `fig25_8_operator.png` (operator points with the lines 25.28/25.29)
//! (e = 0.9, μ = 0.3, β0 = 0.35, Drake's value quoted in §25.5.2).

use std::io::Write;

use glam::DVec3;
use grainflow::hard::operator::{apply, Beta0, Body, Contact, Operator};
use grainflow::io::plot::{Figure, Series, SeriesStyle};

/// Moment-of-inertia factor K = 4I/(mσ²) of a solid sphere.
const K: f64 = 0.4;

/// β and the recoil tangent −v_s'/v_n' of a collision of equal spheres, b at rest, a
/// approaching along x with |v_n|/|v_s| = `ratio` (tangential speed along y).
fn collide(op: &Operator, ratio: f64) -> (f64, f64) {
    let a = Body::sphere(DVec3::new(ratio, 1.0, 0.0), DVec3::ZERO, 1.0, 0.5);
    let b = Body::sphere(DVec3::ZERO, DVec3::ZERO, 1.0, 0.5);
    let c = Contact::new(&a, &b, DVec3::X);
    let (e, beta) = op.coefficients(&c);
    let (mut a2, mut b2) = (a, b);
    apply(&mut a2, &mut b2, DVec3::X, c.impulse(e, beta));
    let after = Contact::new(&a2, &b2, DVec3::X);
    (beta, after.v_s.dot(c.v_s.normalize()) / after.v_n)
}

fn save(fig: &Figure, path: &std::path::Path) -> std::io::Result<()> {
    fig.save(path, 900, 600).map_err(std::io::Error::other)
}

fn main() -> std::io::Result<()> {
    let out = std::path::PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| ".".into()));
    std::fs::create_dir_all(&out)?;
    let (e, mu, beta0) = (0.9, 0.3, 0.35);
    let op = Operator::Walton {
        e,
        mu,
        beta0: Beta0::Constant(beta0),
    };
    let branch = |beta: f64| if beta < beta0 { "sliding" } else { "rolling" };

    let mut f7 = std::fs::File::create(out.join("fig25_7_beta.csv"))?;
    writeln!(f7, "vn_over_vs,beta,branch")?;
    let (mut sliding, mut rolling) = (Vec::new(), Vec::new());
    for k in 1..=400 {
        let ratio = 0.005 * k as f64;
        let (beta, _) = collide(&op, ratio);
        writeln!(f7, "{ratio},{beta},{}", branch(beta))?;
        if beta < beta0 {
            &mut sliding
        } else {
            &mut rolling
        }
        .push((ratio, beta));
    }
    let title = format!("Fig. 25-7: Walton's operator, e = {e}, μ = {mu}, β0 = {beta0}");
    let mut fig = Figure::new(title, "v_n / v_s", "rotational restitution β");
    fig.series.push(Series::new(
        "sliding: β = −1 + μ(1+e)(1+1/K) v_n/v_s (25.23)",
        sliding,
        SeriesStyle::Line,
    ));
    fig.series.push(Series::new(
        "rolling: β = β0 (25.24)",
        rolling,
        SeriesStyle::Line,
    ));
    let transition = (1.0 + beta0) / (mu * (1.0 + e) * (1.0 + 1.0 / K));
    fig.series.push(Series::new(
        "β* past the transition (not used)",
        vec![
            (transition, beta0),
            (1.0, -1.0 + (1.0 + beta0) / transition),
        ],
        SeriesStyle::Line,
    ));
    save(&fig, &out.join("fig25_7_beta.png"))?;

    let mut f8 = std::fs::File::create(out.join("fig25_8_recoil.csv"))?;
    writeln!(f8, "tan_incidence,tan_recoil,branch")?;
    let mut points = Vec::new();
    for k in 1..=60 {
        let tan_in = 0.1 * k as f64;
        let (beta, tan_out) = collide(&op, 1.0 / tan_in);
        writeln!(f8, "{tan_in},{tan_out},{}", branch(beta))?;
        points.push((tan_in, tan_out));
    }
    let line = |f: &dyn Fn(f64) -> f64| vec![(0.0, f(0.0)), (6.0, f(6.0))];
    let title = format!("Fig. 25-8: Walton's operator, e = {e}, μ = {mu}, β0 = {beta0}");
    let mut fig = Figure::new(
        title,
        "tangent of incidence v_s / v_n",
        "tangent of recoil −v_s′ / v_n′",
    );
    fig.series.push(Series::new(
        "rolling line (25.28)",
        line(&|t| -beta0 / e * t),
        SeriesStyle::Line,
    ));
    fig.series.push(Series::new(
        "sliding line (25.29)",
        line(&|t| -mu * (1.0 + 1.0 / e) * (1.0 + 1.0 / K) + t / e),
        SeriesStyle::Line,
    ));
    fig.series
        .push(Series::new("operator", points, SeriesStyle::Markers));
    save(&fig, &out.join("fig25_8_operator.png"))?;
    eprintln!("wrote {}/fig25_7_beta.* and fig25_8_*", out.display());
    Ok(())
}
