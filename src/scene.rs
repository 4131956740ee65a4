//! The scene: one serialisable description of a run (METHOD.md section 8).
//!
//! Its JSON keys are those of the independent reference implementation
//! (`shared/reference/golden.json`, `scene`), so a reference case loads as it is;
//! the forcing keys `f`, `a`, `d` also answer to `frequency`, `amplitude`, `duty`.

use crate::error::Error;
use serde::{Deserialize, Serialize};

/// Which structure generator builds the immersed boundary.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum StructureKind {
    /// The open elastic tube of the paper (section 2).
    Tube,
    /// The 2-D tensioned circle of the paper's Fig. 2.
    Circle,
}

/// Discrete gradient/divergence (METHOD.md section 3).
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Scheme {
    /// Central differences, d_j = sin(k_j h)/h.
    Typical,
    /// Peskin & Printz (1993), the paper's default.
    VolumeConserved,
}

/// Convective term of the momentum equation (METHOD.md section 3).
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case", from = "AdvectionRepr")]
pub enum Advection {
    /// The paper's first-order upwind form (its box mean is not zero).
    Upwind,
    /// Upwind with its box mean removed: momentum changes only by the force.
    UpwindMomentumConserving,
    /// Stokes flow: no convective term.
    Off,
}

/// The reference writes `advection: true/false`; we also take the names.
#[derive(Deserialize)]
#[serde(untagged)]
enum AdvectionRepr {
    Flag(bool),
    Name(AdvectionName),
}

#[derive(Deserialize)]
#[serde(rename_all = "snake_case")]
enum AdvectionName {
    Upwind,
    UpwindMomentumConserving,
    Off,
}

impl From<AdvectionRepr> for Advection {
    fn from(r: AdvectionRepr) -> Self {
        match r {
            AdvectionRepr::Flag(true) | AdvectionRepr::Name(AdvectionName::Upwind) => Advection::Upwind,
            AdvectionRepr::Flag(false) | AdvectionRepr::Name(AdvectionName::Off) => Advection::Off,
            AdvectionRepr::Name(AdvectionName::UpwindMomentumConserving) => {
                Advection::UpwindMomentumConserving
            }
        }
    }
}

/// Rest second difference of the bending triples (METHOD.md section 4).
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum BendingRest {
    /// B0 = the initial second difference: the initial tube is force-free.
    Initial,
    /// B0 = 0, the paper's literal text.
    Straight,
}

/// Target motion of the pumping section (METHOD.md section 5).
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum PumpingKind {
    /// Raised cosine in space and time, max inward motion = a (default).
    RaisedCosine,
    /// The printed formula (2.13), constant terms lost.
    Literal,
    /// Targets stay at X0.
    Off,
}

/// The value of w2 in the volume-conserving averaging symbol.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum VcW2 {
    /// w2 = 1/16 - pi/64, the integral of phi over [3/2, 5/2].
    #[default]
    Integral,
}

fn default_advection() -> Advection {
    Advection::Upwind
}
fn default_cfl_limit() -> f64 {
    1.0
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    pub name: String,
    pub structure: StructureKind,

    // --- periodic box and grid (METHOD.md section 1) ---
    /// cm
    #[serde(rename = "Lx")]
    pub lx: f64,
    /// cm
    #[serde(rename = "Ly")]
    pub ly: f64,
    /// cm
    #[serde(rename = "Lz")]
    pub lz: f64,
    #[serde(rename = "Nx")]
    pub nx: usize,
    #[serde(rename = "Ny")]
    pub ny: usize,
    #[serde(rename = "Nz")]
    pub nz: usize,
    /// cm; optional, derived from L/N; if given it must agree.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub h: Option<f64>,
    /// s, the (largest) time step
    pub dt: f64,

    // --- fluid (section 3) ---
    /// g/cm^3
    pub rho: f64,
    /// g/(cm s)
    pub mu: f64,
    pub scheme: Scheme,
    #[serde(default = "default_advection")]
    pub advection: Advection,
    #[serde(default)]
    pub vc_w2: VcW2,

    // --- tube (section 4) ---
    /// tube radius, cm
    #[serde(rename = "R")]
    pub radius: f64,
    /// tube length, cm
    #[serde(rename = "L")]
    pub length: f64,
    /// points around
    #[serde(rename = "M1")]
    pub m1: usize,
    /// rings along the axis
    #[serde(rename = "M2")]
    pub m2: usize,
    /// tether stiffness, dyne/cm^3
    pub kappa_t: f64,
    /// stretching stiffness, g/s^2
    pub kappa_s: f64,
    /// bending coefficient, g cm^2/s^2
    pub kappa_b: f64,
    pub bending_rest: BendingRest,

    // --- circle (section 8) ---
    /// cm
    #[serde(rename = "circle_R")]
    pub circle_r: f64,
    /// points on the circle; 0 = round(2 pi R / (h/2))
    #[serde(rename = "circle_N")]
    pub circle_n: usize,
    /// g cm/s^2
    pub kappa_c: f64,

    // --- pumping (section 5) ---
    pub pumping: PumpingKind,
    /// forcing frequency, Hz
    #[serde(rename = "f", alias = "frequency")]
    pub frequency: f64,
    /// compression depth, cm
    #[serde(rename = "a", alias = "amplitude")]
    pub amplitude: f64,
    /// compression duration as a fraction of the period
    #[serde(rename = "d", alias = "duty")]
    pub duty: f64,
    /// centre of the pumping section, fraction of L from the left end
    pub pump_center_frac: f64,
    /// length of the pumping section, fraction of L
    pub pump_length_frac: f64,

    // --- diagnostics (section 7) ---
    pub n_stations: usize,
    pub area_subsamples: usize,
    /// tracers and the mixing entropy
    pub mixing: bool,
    pub mixing_cells: [usize; 3],

    // --- run control (ours) ---
    /// The guard stops a run whose CFL number reaches this.
    #[serde(default = "default_cfl_limit")]
    pub cfl_limit: f64,
    /// Worker threads; 0 = automatic (all cores, but one for 3-D grids below 2^17 nodes).
    #[serde(default)]
    pub threads: usize,
}

/// Aliases accepted by [`Scene::set`], mapped to the JSON key.
const ALIASES: &[(&str, &str)] = &[
    ("frequency", "f"),
    ("amplitude", "a"),
    ("duty", "d"),
    ("radius", "R"),
    ("length", "L"),
    ("circle_r", "circle_R"),
];

impl Scene {
    /// The built-in scenes: `paper`, `fast`, `circle`.
    pub fn builtin(name: &str) -> Result<Scene, Error> {
        match name {
            "paper" => Ok(Scene::paper()),
            "fast" => Ok(Scene::fast()),
            "circle" => Ok(Scene::circle()),
            _ => Err(Error::invalid("scene", name, "one of paper, fast, circle (or a JSON scene file)")),
        }
    }

    pub const BUILTIN: [&'static str; 3] = ["paper", "fast", "circle"];

    /// Tables 1 and 2 of the paper.
    pub fn paper() -> Scene {
        Scene {
            name: "paper".into(),
            structure: StructureKind::Tube,
            lx: 4.0,
            ly: 4.0,
            lz: 32.0,
            nx: 32,
            ny: 32,
            nz: 256,
            h: None,
            dt: 0.001,
            rho: 1.0,
            mu: 0.01,
            scheme: Scheme::VolumeConserved,
            advection: Advection::Upwind,
            vc_w2: VcW2::Integral,
            radius: 0.8,
            length: 8.0,
            m1: 80,
            m2: 129,
            kappa_t: 2000.0,
            kappa_s: 200.0,
            kappa_b: 26.5,
            bending_rest: BendingRest::Initial,
            circle_r: 0.5,
            circle_n: 0,
            kappa_c: 50.0,
            pumping: PumpingKind::RaisedCosine,
            frequency: 4.0,
            amplitude: 0.64,
            duty: 0.5,
            pump_center_frac: 0.375,
            pump_length_frac: 0.25,
            n_stations: 5,
            area_subsamples: 16,
            mixing: false,
            mixing_cells: [4, 4, 32],
            cfl_limit: 1.0,
            threads: 0,
        }
    }

    /// Half the paper's resolution in every direction, for demos and tests.
    pub fn fast() -> Scene {
        Scene {
            name: "fast".into(),
            nx: 16,
            ny: 16,
            nz: 128,
            m1: 40,
            m2: 65,
            dt: 0.004,
            ..Scene::paper()
        }
    }

    /// The 2-D volume-conservation check of the paper's Fig. 2.
    pub fn circle() -> Scene {
        Scene {
            name: "circle".into(),
            structure: StructureKind::Circle,
            lx: 2.0,
            ly: 2.0,
            lz: 2.0 / 128.0,
            nx: 128,
            ny: 128,
            nz: 1,
            dt: 1e-4,
            pumping: PumpingKind::Off,
            n_stations: 0,
            ..Scene::paper()
        }
    }

    /// The same scene on a grid `factor` times finer (or coarser): grid, tube
    /// points (M1, M2 - 1) and dt scaled with h, the box and the physics kept.
    pub fn refined(&self, factor: f64) -> Result<Scene, Error> {
        if !(factor.is_finite() && factor > 0.0) {
            return Err(Error::invalid("refinement factor", factor, "a finite number > 0"));
        }
        let scale = |n: usize| ((n as f64) * factor).round().max(1.0) as usize;
        let mut s = self.clone();
        s.nx = scale(self.nx);
        s.ny = scale(self.ny);
        s.nz = if self.nz == 1 { 1 } else { scale(self.nz) };
        if self.nz == 1 {
            s.lz = s.lx / s.nx as f64;
        }
        s.m1 = scale(self.m1);
        s.m2 = scale(self.m2 - 1) + 1;
        s.dt = self.dt / factor;
        s.h = None;
        s.validate()?;
        Ok(s)
    }

    /// The grid spacing, cm.
    pub fn spacing(&self) -> f64 {
        self.lx / self.nx as f64
    }

    /// Reads a scene from JSON; unknown keys and invalid values are refused.
    pub fn from_json(text: &str) -> Result<Scene, Error> {
        let s: Scene = serde_json::from_str(text).map_err(|e| Error::Parse(format!("scene JSON: {e}")))?;
        s.validate()?;
        Ok(s)
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a scene always serialises")
    }

    /// Loads a built-in scene by name, or a JSON scene from a file path.
    pub fn load(name_or_path: &str) -> Result<Scene, Error> {
        if Scene::BUILTIN.contains(&name_or_path) {
            return Scene::builtin(name_or_path);
        }
        let text = std::fs::read_to_string(name_or_path).map_err(|e| {
            Error::invalid(
                "scene",
                name_or_path,
                format!("one of paper, fast, circle, or a readable JSON scene file ({e})"),
            )
        })?;
        Scene::from_json(&text)
    }

    /// The JSON keys a scene has (for messages).
    pub fn keys() -> Vec<String> {
        match serde_json::to_value(Scene::paper()) {
            Ok(serde_json::Value::Object(m)) => m.keys().cloned().collect(),
            _ => Vec::new(),
        }
    }

    /// Sets one parameter from text, as `--set key=value` does: the value is read
    /// as JSON (numbers, true/false, arrays) or else as a string; the scene is
    /// re-validated and left unchanged on error.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), Error> {
        self.set_many(&[(key, value)])
    }

    /// The JSON key an accepted alias stands for (`duty` -> `d`), else the key.
    pub fn canonical_key(key: &str) -> &str {
        ALIASES.iter().find(|(a, _)| *a == key).map(|(_, k)| *k).unwrap_or(key)
    }

    /// Sets several parameters, then validates once: a change that is only valid
    /// together (Nx, Ny and Nz of a new grid) goes through. On error the scene
    /// is left unchanged.
    pub fn set_many<K: AsRef<str>, V: AsRef<str>>(&mut self, changes: &[(K, V)]) -> Result<(), Error> {
        let mut map = match serde_json::to_value(&*self) {
            Ok(serde_json::Value::Object(m)) => m,
            _ => unreachable!("a scene serialises to an object"),
        };
        for (key, value) in changes {
            let (key, value) = (key.as_ref(), value.as_ref());
            let key = Scene::canonical_key(key);
            if key != "h" && !map.contains_key(key) {
                return Err(Error::UnknownKey { key: key.to_string(), known: Scene::keys().join(", ") });
            }
            let v: serde_json::Value =
                serde_json::from_str(value).unwrap_or_else(|_| serde_json::Value::String(value.to_string()));
            map.insert(key.to_string(), v);
            // A changed grid or box makes a stored spacing stale: derive it anew.
            if key != "h" {
                map.remove("h");
            }
            // read each change on its own, so a type error names its key
            serde_json::from_value::<Scene>(serde_json::Value::Object(map.clone()))
                .map_err(|e| Error::invalid(key, value, format!("a value of the key's type ({e})")))?;
        }
        let s: Scene = serde_json::from_value(serde_json::Value::Object(map)).map_err(|e| Error::Parse(e.to_string()))?;
        s.validate()?;
        *self = s;
        Ok(())
    }

    /// Checks every value against its allowed range (issue 2, item 7).
    pub fn validate(&self) -> Result<(), Error> {
        let finite = |k: &str, v: f64| -> Result<(), Error> {
            if v.is_finite() {
                Ok(())
            } else {
                Err(Error::invalid(k, v, "a finite number"))
            }
        };
        let positive = |k: &str, v: f64| -> Result<(), Error> {
            finite(k, v)?;
            if v > 0.0 {
                Ok(())
            } else {
                Err(Error::invalid(k, v, "> 0"))
            }
        };
        let non_negative = |k: &str, v: f64| -> Result<(), Error> {
            finite(k, v)?;
            if v >= 0.0 {
                Ok(())
            } else {
                Err(Error::invalid(k, v, ">= 0"))
            }
        };
        positive("Lx", self.lx)?;
        positive("Ly", self.ly)?;
        positive("Lz", self.lz)?;
        for (k, n) in [("Nx", self.nx), ("Ny", self.ny), ("Nz", self.nz)] {
            if n == 0 {
                return Err(Error::invalid(k, n, ">= 1"));
            }
        }
        if self.nx < 4 || self.ny < 4 {
            return Err(Error::invalid(if self.nx < 4 { "Nx" } else { "Ny" }, self.nx.min(self.ny), ">= 4 (the delta function spans 4 nodes)"));
        }
        if self.nz != 1 && self.nz < 4 {
            return Err(Error::invalid("Nz", self.nz, "1 (2-D) or >= 4"));
        }
        let hx = self.lx / self.nx as f64;
        let hy = self.ly / self.ny as f64;
        let hz = self.lz / self.nz as f64;
        let same = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs());
        if !same(hx, hy) {
            return Err(Error::invalid("Ly/Ny", hy, format!("equal to Lx/Nx = {hx} (one spacing h in all directions)")));
        }
        if !same(hx, hz) {
            return Err(Error::invalid("Lz/Nz", hz, format!("equal to Lx/Nx = {hx} (one spacing h in all directions)")));
        }
        if let Some(h) = self.h {
            finite("h", h)?;
            if !same(h, hx) {
                return Err(Error::invalid("h", h, format!("equal to Lx/Nx = {hx}")));
            }
        }
        positive("dt", self.dt)?;
        positive("rho", self.rho)?;
        non_negative("mu", self.mu)?;
        non_negative("kappa_t", self.kappa_t)?;
        non_negative("kappa_s", self.kappa_s)?;
        non_negative("kappa_b", self.kappa_b)?;
        non_negative("kappa_c", self.kappa_c)?;
        positive("cfl_limit", self.cfl_limit)?;
        non_negative("f", self.frequency)?;
        if self.frequency > 1000.0 {
            return Err(Error::invalid("f", self.frequency, "0 to 1000 Hz"));
        }
        finite("pump_center_frac", self.pump_center_frac)?;
        if !(0.0..=1.0).contains(&self.pump_center_frac) {
            return Err(Error::invalid("pump_center_frac", self.pump_center_frac, "0 to 1"));
        }
        finite("pump_length_frac", self.pump_length_frac)?;
        if !(self.pump_length_frac > 0.0 && self.pump_length_frac <= 1.0) {
            return Err(Error::invalid("pump_length_frac", self.pump_length_frac, "above 0 up to 1"));
        }
        finite("d", self.duty)?;
        if !(self.duty > 0.0 && self.duty <= 1.0) {
            return Err(Error::invalid("d", self.duty, "above 0 up to 1 (the compression duration as a fraction of the period)"));
        }
        match self.structure {
            StructureKind::Tube => {
                positive("R", self.radius)?;
                positive("L", self.length)?;
                if self.m1 < 3 {
                    return Err(Error::invalid("M1", self.m1, ">= 3 points around"));
                }
                if self.m2 < 3 {
                    return Err(Error::invalid("M2", self.m2, ">= 3 rings along the axis"));
                }
                // The wall's delta support (2h) must stay inside the box.
                let room = self.lx.min(self.ly) / 2.0 - 2.0 * hx;
                if self.radius >= room {
                    return Err(Error::invalid("R", self.radius, format!("< {room} (half the box width less the delta support 2h)")));
                }
                if self.length >= self.lz {
                    return Err(Error::invalid("L", self.length, format!("< Lz = {}", self.lz)));
                }
                if self.nz == 1 {
                    return Err(Error::invalid("Nz", self.nz, ">= 4 for a tube (Nz = 1 is the 2-D circle)"));
                }
                non_negative("a", self.amplitude)?;
                if self.amplitude > self.radius {
                    return Err(Error::invalid("a", self.amplitude, format!("0 to the tube radius R = {}", self.radius)));
                }
                if self.area_subsamples == 0 {
                    return Err(Error::invalid("area_subsamples", 0, ">= 1"));
                }
            }
            StructureKind::Circle => {
                positive("circle_R", self.circle_r)?;
                let room = self.lx.min(self.ly) / 2.0 - 2.0 * hx;
                if self.circle_r >= room {
                    return Err(Error::invalid("circle_R", self.circle_r, format!("< {room}")));
                }
                if self.circle_n != 0 && self.circle_n < 3 {
                    return Err(Error::invalid("circle_N", self.circle_n, "0 (automatic) or >= 3"));
                }
                finite("a", self.amplitude)?;
            }
        }
        if self.mixing {
            for (q, &c) in self.mixing_cells.iter().enumerate() {
                if c == 0 {
                    return Err(Error::invalid("mixing_cells", c, format!(">= 1 in direction {q}")));
                }
            }
        }
        if self.threads > 1024 {
            return Err(Error::invalid("threads", self.threads, "0 (all cores) to 1024"));
        }
        Ok(())
    }

    /// Checks a forcing change (frequency, amplitude, duty) without applying it.
    pub fn check_forcing(&self, frequency: f64, amplitude: f64, duty: f64) -> Result<(), Error> {
        let mut s = self.clone();
        s.frequency = frequency;
        s.amplitude = amplitude;
        s.duty = duty;
        s.validate()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_scenes_are_valid_and_round_trip_through_json() {
        for name in Scene::BUILTIN {
            let s = Scene::builtin(name).unwrap();
            s.validate().unwrap();
            assert_eq!(Scene::from_json(&s.to_json()).unwrap(), s);
        }
    }

    #[test]
    fn reference_scene_keys_are_accepted() {
        let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/golden.json"));
        let text = text.expect("tests/data/golden.json (the reference cases) is missing");
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        for (_, case) in v["cases"].as_object().unwrap() {
            Scene::from_json(&case["scene"].to_string()).unwrap();
        }
    }

    #[test]
    fn invalid_values_are_refused_naming_the_key() {
        let cases: &[(&str, &str, &str)] = &[
            ("Nx", "0", "Nx"),
            ("Nx", "20", "Ly/Ny"),
            ("M1", "2", "M1"),
            ("R", "1.9", "R"),
            ("a", "0.9", "a"),
            ("d", "0", "d"),
            ("d", "1.5", "d"),
            ("mu", "-1", "mu"),
            ("dt", "0", "dt"),
            ("scheme", "fancy", "scheme"),
        ];
        for (k, v, named) in cases {
            let mut s = Scene::fast();
            let err = s.set(k, v).unwrap_err();
            let msg = err.to_string();
            assert!(msg.contains(named), "{k}={v}: {msg}");
            assert_eq!(s, Scene::fast(), "scene changed by a refused set");
        }
        let mut s = Scene::fast();
        assert!(matches!(s.set("bogus", "1"), Err(Error::UnknownKey { .. })));
        assert!(Scene::from_json(&Scene::fast().to_json().replace("\"mu\"", "\"muu\"")).is_err());
    }

    #[test]
    fn aliases_and_grid_changes_are_taken() {
        let mut s = Scene::fast();
        s.set("frequency", "2.5").unwrap();
        assert_eq!(s.frequency, 2.5);
        s.set("advection", "upwind_momentum_conserving").unwrap();
        assert_eq!(s.advection, Advection::UpwindMomentumConserving);
        // a new grid goes through when its three sizes change together
        let mut g = Scene::fast();
        assert!(g.set("Nx", "32").is_err());
        g.set_many(&[("Nx", "32"), ("Ny", "32"), ("Nz", "256")]).unwrap();
        assert_eq!((g.nx, g.spacing()), (32, 0.125));
        let r = Scene::fast().refined(2.0).unwrap();
        assert_eq!((r.nx, r.nz, r.m1, r.m2, r.dt), (32, 256, 80, 129, 0.002));
    }
}
