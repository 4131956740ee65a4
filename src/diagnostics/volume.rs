//! The wall's displacement at the pumping centre and the enclosed volume (docs/method.md 7).

use crate::structure::TubeGeometry;

/// Mean over the ring nearest z_c of R - distance to the fixed axis, cm.
pub fn wall_displacement(points: &[[f64; 3]], g: &TubeGeometry, ring: usize) -> f64 {
    let mut sum = 0.0;
    for k2 in 0..g.m1 {
        let x = &points[g.index(ring, k2)];
        let (dx, dy) = (x[0] - g.axis[0], x[1] - g.axis[1]);
        sum += g.radius - (dx * dx + dy * dy).sqrt();
    }
    sum / g.m1 as f64
}

#[inline]
fn triple(a: &[f64; 3], b: &[f64; 3], c: &[f64; 3]) -> f64 {
    a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0])
}

/// Volume enclosed by the tube wall (quads split along (k1,k2)-(k1+1,k2+1)) and
/// fan caps from each end ring's mean point, by the divergence theorem, cm^3.
pub fn enclosed_volume(points: &[[f64; 3]], g: &TubeGeometry) -> f64 {
    let (m1, m2) = (g.m1, g.m2);
    let p = |k1: usize, k2: usize| &points[g.index(k1, k2 % m1)];
    let mut six_v = 0.0;
    // outward normals: (theta direction) x (axial direction) points away from the axis
    for k1 in 0..m2 - 1 {
        for k2 in 0..m1 {
            let (p00, p10, p11, p01) = (p(k1, k2), p(k1 + 1, k2), p(k1 + 1, k2 + 1), p(k1, k2 + 1));
            six_v += triple(p00, p01, p11) + triple(p00, p11, p10);
        }
    }
    let centre = |k1: usize| {
        let mut c = [0.0; 3];
        for k2 in 0..m1 {
            for (cq, v) in c.iter_mut().zip(p(k1, k2)) {
                *cq += v;
            }
        }
        c.map(|v| v / m1 as f64)
    };
    let (c0, c1) = (centre(0), centre(m2 - 1));
    for k2 in 0..m1 {
        six_v += triple(&c0, p(0, k2 + 1), p(0, k2));
        six_v += triple(&c1, p(m2 - 1, k2), p(m2 - 1, k2 + 1));
    }
    six_v / 6.0
}
