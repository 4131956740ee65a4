//! The pump map (docs/pumpmap.md, "The map"): the JSON file that
//! scripts/results/pump_map.py writes, checked when it is read, and its
//! interpolation over (f, a, d).
//!
//! Only the file's `fit` and its scene's name are read here; the points it was
//! fitted from, the errors and the provenance stay in the file for the reader.
//!
//! - Along the frequency line (a0, d0): piecewise linear in f (a spline through so
//!   few samples of a curve that changes sign between neighbours overshoots; linear
//!   pieces stay between their two nodes).
//! - Off the line: (a, d) enter as a factor measured on the grid at one frequency
//!   f_g, bilinear in (a, d): X(f, a, d) = X(f; a0, d0) X(f_g; a, d) / X(f_g; a0, d0)
//!   for Q0, R_p and each complex harmonic. The separable form is an assumption;
//!   the off-grid 3-D checks measure its error.
//! - Outside the box of the nodes (and the heads every node was run at) nothing is
//!   extrapolated: `check` says which variable lies outside and the bounds.

use serde::Deserialize;

use crate::ode::MAX_HARMONICS;

/// The file's format name and version, which the reader requires.
pub const FORMAT: &str = "tubepump-pump-map";
pub const VERSION: u32 = 1;

#[derive(Clone, Debug, Deserialize)]
struct File {
    format: String,
    version: u32,
    scene: SceneInfo,
    fit: Fit,
}

#[derive(Clone, Debug, Deserialize)]
struct SceneInfo {
    name: String,
}

#[derive(Clone, Debug, Deserialize)]
struct Fit {
    /// the loop's inertance L, g/cm^4
    inertance: f64,
    /// the heads every node was run at: [lowest, highest], dyne/cm^2
    heads: [f64; 2],
    /// (a0, d0) of the frequency line
    reference: Reference,
    line: Vec<LineNode>,
    grid: Option<Grid>,
}

#[derive(Clone, Copy, Debug, Deserialize)]
struct Reference {
    a: f64,
    d: f64,
}

#[derive(Clone, Debug, Deserialize)]
struct LineNode {
    f: f64,
    #[serde(flatten)]
    node: FileNode,
}

#[derive(Clone, Debug, Deserialize)]
struct FileNode {
    #[serde(rename = "Q0")]
    q0: f64,
    #[serde(rename = "R_p")]
    r_p: f64,
    /// q_n = [re, im], n = 1.., in Q = Qbar + sum Re(q_n exp(2 pi i n theta))
    harmonics: Vec<[f64; 2]>,
}

#[derive(Clone, Debug, Deserialize)]
struct Grid {
    f: f64,
    a: Vec<f64>,
    d: Vec<f64>,
    /// nodes[i][j] at (a[i], d[j])
    nodes: Vec<Vec<FileNode>>,
}

/// Q0, R_p and the waveform's harmonics at one forcing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Node {
    /// free flow, cm^3/s
    pub q0: f64,
    /// internal resistance, dyne s/cm^5 (> 0)
    pub r_p: f64,
    pub harmonics: [[f64; 2]; MAX_HARMONICS],
}

impl Node {
    fn lerp(a: &Node, b: &Node, w: f64) -> Node {
        let mut harmonics = [[0.0; 2]; MAX_HARMONICS];
        for (h, (x, y)) in harmonics.iter_mut().zip(a.harmonics.iter().zip(&b.harmonics)) {
            *h = [x[0] + w * (y[0] - x[0]), x[1] + w * (y[1] - x[1])];
        }
        Node { q0: a.q0 + w * (b.q0 - a.q0), r_p: a.r_p + w * (b.r_p - a.r_p), harmonics }
    }
}

/// Range of one input: its lowest and highest value in the map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    pub lo: f64,
    pub hi: f64,
}

impl Bounds {
    fn tolerance(&self) -> f64 {
        1e-9 * self.lo.abs().max(self.hi.abs()).max(1.0)
    }
    pub fn contains(&self, x: f64) -> bool {
        x.is_finite() && x >= self.lo - self.tolerance() && x <= self.hi + self.tolerance()
    }
    fn clamp(&self, x: f64) -> f64 {
        x.clamp(self.lo, self.hi)
    }
}

/// The inputs the map bounds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Input {
    Frequency,
    Amplitude,
    Duty,
    Head,
}

impl Input {
    pub fn name(self) -> &'static str {
        match self {
            Input::Frequency => "frequency",
            Input::Amplitude => "amplitude",
            Input::Duty => "duty",
            Input::Head => "pressure_head",
        }
    }
    fn unit(self) -> &'static str {
        match self {
            Input::Frequency => " Hz",
            Input::Amplitude => " cm",
            Input::Duty => "",
            Input::Head => " dyne/cm2",
        }
    }
}

/// The (a, d) grid at one frequency, checked.
#[derive(Clone, Debug)]
struct GridNodes {
    a: Vec<f64>,
    d: Vec<f64>,
    /// nodes[i][j] at (a[i], d[j])
    nodes: Vec<Vec<Node>>,
    /// the line's node at the grid's frequency (the grid's centre, (a0, d0))
    centre: Node,
}

/// A checked map, ready to interpolate.
#[derive(Clone, Debug)]
pub struct Map {
    pub scene: String,
    pub inertance: f64,
    pub n_harmonics: usize,
    reference: Reference,
    line_f: Vec<f64>,
    line: Vec<Node>,
    grid: Option<GridNodes>,
    pub frequency: Bounds,
    pub amplitude: Bounds,
    pub duty: Bounds,
    pub head: Bounds,
}

fn finite(what: &str, x: f64) -> Result<(), String> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(format!("{what} is {x}: a finite number is needed"))
    }
}

fn increasing(what: &str, xs: &[f64]) -> Result<(), String> {
    if xs.is_empty() {
        return Err(format!("{what} is empty"));
    }
    for x in xs {
        finite(what, *x)?;
    }
    if xs.windows(2).any(|w| w[1] <= w[0]) {
        return Err(format!("{what} must increase strictly: {xs:?}"));
    }
    Ok(())
}

fn node(what: &str, n: &FileNode, n_harmonics: usize) -> Result<Node, String> {
    finite(&format!("{what} Q0"), n.q0)?;
    if !(n.r_p.is_finite() && n.r_p > 0.0) {
        return Err(format!("{what} R_p is {}: allowed > 0 (a pump curve whose flow falls with the head)", n.r_p));
    }
    if n.harmonics.len() != n_harmonics {
        return Err(format!("{what} has {} harmonics, the map's first node {n_harmonics}", n.harmonics.len()));
    }
    let mut harmonics = [[0.0; 2]; MAX_HARMONICS];
    for (k, h) in n.harmonics.iter().enumerate() {
        finite(&format!("{what} harmonic {}", k + 1), h[0])?;
        finite(&format!("{what} harmonic {}", k + 1), h[1])?;
        harmonics[k] = *h;
    }
    Ok(Node { q0: n.q0, r_p: n.r_p, harmonics })
}

/// The segment of a sorted axis that holds x (clamped) and the weight of its upper end.
fn segment(xs: &[f64], x: f64) -> (usize, f64) {
    if xs.len() == 1 {
        return (0, 0.0);
    }
    let i = xs.partition_point(|&v| v <= x).clamp(1, xs.len() - 1) - 1;
    (i, ((x - xs[i]) / (xs[i + 1] - xs[i])).clamp(0.0, 1.0))
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1e-12)
}

impl Map {
    /// Reads and checks a map's JSON text.
    pub fn parse(text: &str) -> Result<Map, String> {
        let file: File = serde_json::from_str(text).map_err(|e| format!("not a pump map: {e}"))?;
        if file.format != FORMAT || file.version != VERSION {
            return Err(format!(
                "format `{}` version {}: this FMU reads `{FORMAT}` version {VERSION}",
                file.format, file.version
            ));
        }
        let fit = file.fit;
        if !(fit.inertance.is_finite() && fit.inertance > 0.0) {
            return Err(format!("inertance {}: allowed > 0 g/cm4", fit.inertance));
        }
        let [h_lo, h_hi] = fit.heads;
        finite("heads", h_lo)?;
        finite("heads", h_hi)?;
        if h_hi < h_lo {
            return Err(format!("heads [{h_lo}, {h_hi}] must be [lowest, highest]"));
        }
        finite("reference a", fit.reference.a)?;
        finite("reference d", fit.reference.d)?;
        let line_f: Vec<f64> = fit.line.iter().map(|n| n.f).collect();
        increasing("the frequency line's f", &line_f)?;
        if line_f[0] <= 0.0 {
            return Err(format!("the frequency line starts at f = {}: allowed > 0 Hz", line_f[0]));
        }
        let n_harmonics = fit.line[0].node.harmonics.len();
        if n_harmonics > MAX_HARMONICS {
            return Err(format!("{n_harmonics} harmonics: allowed at most {MAX_HARMONICS}"));
        }
        let line = fit
            .line
            .iter()
            .map(|n| node(&format!("the line's node at f = {}", n.f), &n.node, n_harmonics))
            .collect::<Result<Vec<_>, _>>()?;
        let Reference { a: a0, d: d0 } = fit.reference;
        let mut amplitude = Bounds { lo: a0, hi: a0 };
        let mut duty = Bounds { lo: d0, hi: d0 };
        let grid = match fit.grid {
            None => None,
            Some(g) => {
                increasing("the grid's a", &g.a)?;
                increasing("the grid's d", &g.d)?;
                if g.nodes.len() != g.a.len() || g.nodes.iter().any(|row| row.len() != g.d.len()) {
                    return Err(format!("the grid's nodes must be {} rows (a) of {} (d)", g.a.len(), g.d.len()));
                }
                let nodes = g
                    .nodes
                    .iter()
                    .enumerate()
                    .map(|(i, row)| {
                        row.iter()
                            .enumerate()
                            .map(|(j, n)| node(&format!("the grid's node at a = {}, d = {}", g.a[i], g.d[j]), n, n_harmonics))
                            .collect::<Result<Vec<_>, _>>()
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                let (Some(i0), Some(j0)) = (g.a.iter().position(|&a| close(a, a0)), g.d.iter().position(|&d| close(d, d0)))
                else {
                    return Err(format!("the grid's a {:?} and d {:?} must hold the line's (a, d) = ({a0}, {d0})", g.a, g.d));
                };
                let Some(k) = line_f.iter().position(|&f| close(f, g.f)) else {
                    return Err(format!("the grid's frequency {} is none of the line's {line_f:?}", g.f));
                };
                // the grid's centre is the line's node at f_g: one measurement, one value
                let (c, l) = (&nodes[i0][j0], &line[k]);
                let same = close(c.q0, l.q0)
                    && close(c.r_p, l.r_p)
                    && (0..n_harmonics)
                        .all(|n| close(c.harmonics[n][0], l.harmonics[n][0]) && close(c.harmonics[n][1], l.harmonics[n][1]));
                if !same {
                    return Err(format!("the grid's node at (a, d) = ({a0}, {d0}) differs from the line's node at f = {}", g.f));
                }
                // the factors divide by the centre: it must not vanish
                if c.q0 == 0.0 || (0..n_harmonics).any(|n| c.harmonics[n] == [0.0, 0.0]) {
                    return Err(format!(
                        "the grid's centre (f = {}, a = {a0}, d = {d0}) has Q0 or a harmonic exactly 0: the (a, d) factor is undefined",
                        g.f
                    ));
                }
                amplitude = Bounds { lo: g.a[0], hi: *g.a.last().unwrap() };
                duty = Bounds { lo: g.d[0], hi: *g.d.last().unwrap() };
                let centre = line[k];
                Some(GridNodes { a: g.a, d: g.d, nodes, centre })
            }
        };
        Ok(Map {
            scene: file.scene.name,
            inertance: fit.inertance,
            n_harmonics,
            reference: fit.reference,
            frequency: Bounds { lo: line_f[0], hi: *line_f.last().unwrap() },
            line_f,
            line,
            grid,
            amplitude,
            duty,
            head: Bounds { lo: h_lo, hi: h_hi },
        })
    }

    pub fn bounds(&self, input: Input) -> Bounds {
        match input {
            Input::Frequency => self.frequency,
            Input::Amplitude => self.amplitude,
            Input::Duty => self.duty,
            Input::Head => self.head,
        }
    }

    /// Ok when the value lies in the map; otherwise the message naming the
    /// variable, the value and the map's range.
    pub fn check(&self, input: Input, x: f64) -> Result<(), String> {
        self.check_extended(input, x, 0.0)
    }

    /// As `check`, with the heads taken `head_extrapolation` (>= 0) beyond the
    /// map's on either side (the pump curve's line extended, which the user asked
    /// for); the other inputs are never extended.
    pub fn check_extended(&self, input: Input, x: f64, head_extrapolation: f64) -> Result<(), String> {
        let b = self.bounds(input);
        if b.contains(x) {
            return Ok(());
        }
        if input == Input::Head && head_extrapolation > 0.0 {
            let wide = Bounds { lo: b.lo - head_extrapolation, hi: b.hi + head_extrapolation };
            if wide.contains(x) {
                return Ok(());
            }
            return Err(format!(
                "invalid value {x} for `{}`: outside the pump map of `{}` and its extrapolation, allowed {} to {}{} (the map's heads {} to {} and head_extrapolation = {} beyond them)",
                input.name(),
                self.scene,
                wide.lo,
                wide.hi,
                input.unit(),
                b.lo,
                b.hi,
                head_extrapolation
            ));
        }
        let range = if b.lo == b.hi { format!("exactly {}", b.lo) } else { format!("{} to {}", b.lo, b.hi) };
        Err(format!(
            "invalid value {x} for `{}`: outside the pump map of `{}`, allowed {range}{} (the map is never extrapolated)",
            input.name(),
            self.scene,
            input.unit()
        ))
    }

    /// Q0, R_p and the harmonics at (f, a, d), which `check` has passed.
    pub fn at(&self, f: f64, a: f64, d: f64) -> Node {
        let (i, w) = segment(&self.line_f, self.frequency.clamp(f));
        let on_line = if self.line.len() == 1 { self.line[0] } else { Node::lerp(&self.line[i], &self.line[i + 1], w) };
        let Some(grid) = &self.grid else {
            return on_line;
        };
        let (ga, gd) = (&grid.a, &grid.d);
        let (i, wa) = segment(ga, self.amplitude.clamp(a));
        let (j, wd) = segment(gd, self.duty.clamp(d));
        let pick = |i: usize, j: usize| grid.nodes[i.min(ga.len() - 1)][j.min(gd.len() - 1)];
        let low = Node::lerp(&pick(i, j), &pick(i, j + 1), wd);
        let high = Node::lerp(&pick(i + 1, j), &pick(i + 1, j + 1), wd);
        let g = Node::lerp(&low, &high, wa);
        let centre = grid.centre;
        let mut out = on_line;
        out.q0 = on_line.q0 * g.q0 / centre.q0;
        out.r_p = on_line.r_p * g.r_p / centre.r_p;
        for n in 0..self.n_harmonics {
            // complex factor g_n / c_n applied to the line's q_n
            let [gr, gi] = g.harmonics[n];
            let [cr, ci] = centre.harmonics[n];
            let den = cr * cr + ci * ci;
            let (fr, fi) = ((gr * cr + gi * ci) / den, (gi * cr - gr * ci) / den);
            let [lr, li] = on_line.harmonics[n];
            out.harmonics[n] = [lr * fr - li * fi, lr * fi + li * fr];
        }
        out
    }

    /// (a0, d0), the frequency line's amplitude and duty.
    pub fn reference(&self) -> (f64, f64) {
        (self.reference.a, self.reference.d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn node_json(q0: f64, r_p: f64, h: [f64; 2]) -> String {
        format!(r#"{{"Q0": {q0}, "R_p": {r_p}, "harmonics": [[{}, {}]]}}"#, h[0], h[1])
    }

    fn map_json(grid: bool) -> String {
        let line = [(1.0, 1.0, 20.0, [0.5, 0.1]), (4.0, 2.0, 18.0, [1.0, -0.5]), (8.0, -1.0, 22.0, [0.2, 0.2])]
            .iter()
            .map(|(f, q, r, h)| {
                let n = node_json(*q, *r, *h);
                format!(r#"{{"f": {f}, {}"#, &n[1..])
            })
            .collect::<Vec<_>>()
            .join(",");
        let grid = if grid {
            format!(
                r#", "grid": {{"f": 4, "a": [0.32, 0.64], "d": [0.2, 0.5], "nodes": [[{}, {}], [{}, {}]]}}"#,
                node_json(0.5, 30.0, [0.3, 0.0]),
                node_json(1.0, 24.0, [0.5, 0.1]),
                node_json(1.5, 16.0, [2.0, 1.0]),
                node_json(2.0, 18.0, [1.0, -0.5])
            )
        } else {
            String::new()
        };
        format!(
            r#"{{"format": "tubepump-pump-map", "version": 1, "scene": {{"name": "toy"}},
            "fit": {{"inertance": 2.0, "heads": [0, 20], "reference": {{"a": 0.64, "d": 0.5}}, "line": [{line}]{grid}}}}}"#
        )
    }

    #[test]
    fn nodes_are_returned_and_frequency_is_linear_between_them() {
        let m = Map::parse(&map_json(false)).unwrap();
        let n = m.at(4.0, 0.64, 0.5);
        assert_eq!((n.q0, n.r_p, n.harmonics[0]), (2.0, 18.0, [1.0, -0.5]));
        let mid = m.at(6.0, 0.64, 0.5);
        assert!((mid.q0 - 0.5).abs() < 1e-15 && (mid.r_p - 20.0).abs() < 1e-12, "{mid:?}");
        assert!((m.at(1.0, 0.64, 0.5).q0 - 1.0).abs() < 1e-15 && (m.at(8.0, 0.64, 0.5).q0 + 1.0).abs() < 1e-15);
    }

    #[test]
    fn the_grid_gives_its_nodes_at_its_frequency_and_scales_the_line_elsewhere() {
        let m = Map::parse(&map_json(true)).unwrap();
        let n = m.at(4.0, 0.32, 0.2);
        assert!((n.q0 - 0.5).abs() < 1e-15 && (n.r_p - 30.0).abs() < 1e-12 && n.harmonics[0] == [0.3, 0.0], "{n:?}");
        // at 8 Hz the factor of (0.64, 0.2) on Q0 is 1.5/2: -1 -> -0.75; on q_1 (2 + i)/(1 - 0.5i) = 1.2 + 1.6i
        let n = m.at(8.0, 0.64, 0.2);
        assert!((n.q0 + 0.75).abs() < 1e-15, "{n:?}");
        assert!((n.r_p - 22.0 * 16.0 / 18.0).abs() < 1e-12, "{n:?}");
        let want = [0.2 * 1.2 - 0.2 * 1.6, 0.2 * 1.6 + 0.2 * 1.2];
        assert!((n.harmonics[0][0] - want[0]).abs() < 1e-12 && (n.harmonics[0][1] - want[1]).abs() < 1e-12, "{n:?}");
        // bilinear in (a, d) at the grid's frequency
        let c = m.at(4.0, 0.48, 0.35);
        assert!((c.q0 - 1.25).abs() < 1e-12, "{c:?}");
    }

    #[test]
    fn outside_the_map_is_refused_with_its_bounds() {
        let m = Map::parse(&map_json(true)).unwrap();
        let e = m.check(Input::Frequency, 8.5).unwrap_err();
        assert!(e.contains("invalid value 8.5 for `frequency`") && e.contains("allowed 1 to 8 Hz"), "{e}");
        let e = m.check(Input::Head, -1.0).unwrap_err();
        assert!(e.contains("`pressure_head`") && e.contains("0 to 20 dyne/cm2"), "{e}");
        assert!(m.check(Input::Amplitude, 0.64).is_ok() && m.check(Input::Amplitude, 0.65).is_err());
        // without a grid the line's (a, d) is the only one
        let m = Map::parse(&map_json(false)).unwrap();
        let e = m.check(Input::Duty, 0.4).unwrap_err();
        assert!(e.contains("allowed exactly 0.5"), "{e}");
    }

    #[test]
    fn bad_maps_are_refused_with_the_reason() {
        let good = map_json(true);
        for (from, to, says) in [
            ("\"R_p\": 18,", "\"R_p\": -18,", "allowed > 0"),
            ("\"f\": 8", "\"f\": 3", "increase strictly"),
            ("\"a\": [0.32, 0.64]", "\"a\": [0.32, 0.6]", "must hold the line's"),
            ("\"version\": 1", "\"version\": 2", "version 2"),
            ("\"inertance\": 2.0", "\"inertance\": 0", "inertance 0"),
        ] {
            assert!(good.contains(from), "{from}");
            let e = Map::parse(&good.replacen(from, to, 1)).unwrap_err();
            assert!(e.contains(says), "{from} -> {to}: {e}");
        }
        // the grid's centre must be the line's node at its frequency
        let bad = good.replace(&node_json(2.0, 18.0, [1.0, -0.5]), &node_json(2.1, 18.0, [1.0, -0.5]));
        assert!(Map::parse(&bad).unwrap_err().contains("differs from the line's node"));
    }
}
