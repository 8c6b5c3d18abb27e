//! The point of a triangle nearest to a given point (Ericson, *Real-Time Collision
//! Detection*, §5.1.5), and which part of the triangle it lies on.
//!
//! The plane of the triangle abc is cut into seven Voronoi regions: three of the vertices,
//! three of the edges and the face. With ab = b − a, ac = c − a and the dot products
//! d₁ = ab·(p − a), d₂ = ac·(p − a), d₃ = ab·(p − b), d₄ = ac·(p − b), d₅ = ab·(p − c),
//! d₆ = ac·(p − c), the point p projects
//!
//! - onto vertex a when d₁ ≤ 0 and d₂ ≤ 0; onto b when d₃ ≥ 0 and d₄ ≤ d₃; onto c when
//!   d₆ ≥ 0 and d₅ ≤ d₆;
//! - onto edge ab when v_c = d₁d₄ − d₃d₂ ≤ 0, d₁ ≥ 0, d₃ ≤ 0 (at a + d₁/(d₁ − d₃) ab); onto
//!   ac when v_b = d₅d₂ − d₁d₆ ≤ 0, d₂ ≥ 0, d₆ ≤ 0 (at a + d₂/(d₂ − d₆) ac); onto bc when
//!   v_a = d₃d₆ − d₅d₄ ≤ 0, d₄ − d₃ ≥ 0, d₅ − d₆ ≥ 0 (at b + (d₄ − d₃)/((d₄ − d₃) + (d₅ − d₆)) (c − b));
//! - onto the face otherwise, at a + v ab + w ac with the barycentric v = v_b/(v_a + v_b + v_c),
//!   w = v_c/(v_a + v_b + v_c).

use glam::DVec3;

/// Which part of a triangle (a, b, c) holds the point nearest to a given point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Region {
    /// The interior of the face.
    Face,
    /// An edge: 0 = ab, 1 = bc, 2 = ca.
    Edge(u8),
    /// A vertex: 0 = a, 1 = b, 2 = c.
    Vertex(u8),
}

/// The point of triangle `t` = [a, b, c] nearest to `p`, and the region it lies in.
pub fn closest_point(p: DVec3, t: &[DVec3; 3]) -> (DVec3, Region) {
    let [a, b, c] = *t;
    let (ab, ac) = (b - a, c - a);
    let ap = p - a;
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, Region::Vertex(0));
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return (b, Region::Vertex(1));
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return (a + (d1 / (d1 - d3)) * ab, Region::Edge(0));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return (c, Region::Vertex(2));
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return (a + (d2 / (d2 - d6)) * ac, Region::Edge(2));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return (b + w * (c - b), Region::Edge(1));
    }
    let denom = 1.0 / (va + vb + vc);
    (a + (vb * denom) * ab + (vc * denom) * ac, Region::Face)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A right triangle in the plane z = 0 with its legs along x and y.
    const T: [DVec3; 3] = [
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(2.0, 0.0, 0.0),
        DVec3::new(0.0, 2.0, 0.0),
    ];

    fn check(p: DVec3, point: DVec3, region: Region) {
        let (q, r) = closest_point(p, &T);
        assert_eq!(r, region, "region of {p}");
        assert!(
            (q - point).length() < 1e-14,
            "nearest to {p}: {q}, expected {point}"
        );
    }

    #[test]
    fn the_face_region_projects_onto_the_plane() {
        check(
            DVec3::new(0.5, 0.7, 3.0),
            DVec3::new(0.5, 0.7, 0.0),
            Region::Face,
        );
        check(
            DVec3::new(0.5, 0.7, -1.0),
            DVec3::new(0.5, 0.7, 0.0),
            Region::Face,
        );
    }

    #[test]
    fn each_edge_region_projects_onto_its_edge() {
        // Below ab (y < 0), left of ca (x < 0), beyond the hypotenuse bc (x + y > 2).
        check(
            DVec3::new(1.2, -0.5, 0.3),
            DVec3::new(1.2, 0.0, 0.0),
            Region::Edge(0),
        );
        check(
            DVec3::new(-0.4, 1.5, 0.3),
            DVec3::new(0.0, 1.5, 0.0),
            Region::Edge(2),
        );
        // (1.5, 1.5) projects along (1, 1)/√2 onto (1, 1) on bc.
        check(
            DVec3::new(1.5, 1.5, 0.2),
            DVec3::new(1.0, 1.0, 0.0),
            Region::Edge(1),
        );
    }

    #[test]
    fn each_vertex_region_returns_its_vertex() {
        check(DVec3::new(-1.0, -0.5, 0.5), T[0], Region::Vertex(0));
        check(DVec3::new(3.0, -0.1, -0.5), T[1], Region::Vertex(1));
        check(DVec3::new(-0.1, 3.0, 0.5), T[2], Region::Vertex(2));
        // Beyond b along ab, but within the strip of bc: edge bc, not vertex b.
        check(
            DVec3::new(2.5, 0.8, 0.0),
            DVec3::new(1.85, 0.15, 0.0),
            Region::Edge(1),
        );
    }

    #[test]
    fn the_nearest_point_is_no_farther_than_any_sampled_point() {
        // A tilted triangle and points around it: no point of a barycentric grid on the
        // triangle is nearer than the one returned.
        let t = [
            DVec3::new(0.3, -0.2, 0.1),
            DVec3::new(1.7, 0.4, -0.6),
            DVec3::new(-0.5, 1.1, 0.9),
        ];
        for i in 0..7 {
            for j in 0..7 {
                let p = DVec3::new(-1.5 + 0.5 * i as f64, -1.2 + 0.45 * j as f64, 0.7);
                let d = (closest_point(p, &t).0 - p).length();
                for u in 0..=20 {
                    for v in 0..=20 - u {
                        let (u, v) = (u as f64 / 20.0, v as f64 / 20.0);
                        let q = t[0] + u * (t[1] - t[0]) + v * (t[2] - t[0]);
                        assert!(
                            d <= (q - p).length() + 1e-12,
                            "{p}: {d} > {}",
                            (q - p).length()
                        );
                    }
                }
            }
        }
    }
}
