//! The CSV tables of a laboratory study.

use super::run::Row;
use std::fmt::Write as _;

fn opt(x: Option<f64>) -> String {
    x.map_or(String::new(), |v| format!("{v:.8e}"))
}

pub(super) fn collisions_csv(rows: &[Row]) -> String {
    let mut s = String::from(
        "label,normal_speed,slip_speed,rebound_normal,rebound_slip,restitution,beta,tan_incidence,\
         tan_recoil,contact_time,max_overlap,dt,separated,restitution_theory,contact_time_theory,\
         operator_recoil_theory\n",
    );
    for r in rows {
        let o = &r.outcome;
        let _ = writeln!(
            s,
            "\"{}\",{:.8e},{:.8e},{:.8e},{:.8e},{:.8e},{:.8e},{:.8e},{:.8e},{:.8e},{:.8e},{:.8e},{},{},{},{}",
            r.label,
            o.normal_speed,
            o.slip_speed,
            o.rebound_normal,
            o.rebound_slip,
            o.restitution(),
            o.beta(),
            o.tan_incidence(),
            o.tan_recoil(),
            o.contact_time,
            o.max_overlap,
            o.dt,
            o.separated,
            opt(r.restitution_theory),
            opt(r.contact_time_theory),
            opt(r.operator_theory),
        );
    }
    s
}

pub(super) fn traces_csv(rows: &[Row]) -> String {
    let mut s =
        String::from("label,normal_speed,slip_speed,time,overlap,normal_force,tangential_force\n");
    for r in rows {
        let o = &r.outcome;
        for p in &o.trace {
            let _ = writeln!(
                s,
                "\"{}\",{:.8e},{:.8e},{:.8e},{:.8e},{:.8e},{:.8e}",
                r.label,
                o.normal_speed,
                o.slip_speed,
                p.time,
                p.overlap,
                p.normal_force,
                p.tangential_force
            );
        }
    }
    s
}

pub(super) fn loop_csv(loops: &[(String, Vec<(f64, f64)>)]) -> String {
    let mut s = String::from("label,overlap,normal_force\n");
    for (label, points) in loops {
        for (a, n) in points {
            let _ = writeln!(s, "\"{label}\",{a:.8e},{n:.8e}");
        }
    }
    s
}
