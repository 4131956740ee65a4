//! The scene: one serialisable description of a run (METHOD.md section 8).
//!
//! A scene is the box, the grid, the fluid and the run control, plus the parts
//! it is made of (`parts.rs`): the tube or the circle, and optionally the
//! pumping, the baffle and the load (section 9), the mixing tracers. Its JSON is
//! flat, with METHOD.md's key names (those of the independent reference
//! implementation), and holds the keys of its parts and no others; a key that
//! belongs to no part of the scene is refused with a message naming the scene's
//! parts. The forcing keys `f`, `a`, `d` also answer to `frequency`,
//! `amplitude`, `duty`.
//!
//! Which parts a JSON scene has is read from five keys: `structure` (`tube` or
//! `circle`), `pumping` (`raised_cosine`, `literal`, or `off`: targets at rest,
//! the forcing clock running; no key = no pumping part), `baffle`
//! (true/false), `dp` (the load: present = a load) and `mixing` (true/false).

mod limits;
mod parts;
mod source;

pub use limits::{estimate_memory_bytes, memory_limit_bytes, Limits, MEMORY_LIMIT_ENV};
pub use parts::{
    BafflePart, BendingRest, CirclePart, LoadPart, MixingPart, PumpingKind, PumpingPart, TubePart, KAPPA_BF_DEFAULT,
};
pub use source::SceneSource;

use crate::error::Error;
use crate::forcing::Forcing;
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

/// Which structure the scene immerses (the JSON key `structure`).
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
            AdvectionRepr::Name(AdvectionName::UpwindMomentumConserving) => Advection::UpwindMomentumConserving,
        }
    }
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

/// The parts of a scene; `None` = the scene does not have it (and its JSON has
/// none of its keys). Exactly one of `tube`, `circle` is present.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Parts {
    pub tube: Option<TubePart>,
    pub circle: Option<CirclePart>,
    pub pumping: Option<PumpingPart>,
    pub baffle: Option<BafflePart>,
    pub load: Option<LoadPart>,
    pub mixing: Option<MixingPart>,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Scene {
    pub name: String,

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

    // --- run control (ours) ---
    /// The guard stops a run whose CFL number reaches this.
    #[serde(default = "default_cfl_limit")]
    pub cfl_limit: f64,
    /// Worker threads; 0 = automatic (all cores, but one for 3-D grids below 2^17 nodes).
    #[serde(default)]
    pub threads: usize,

    /// The parts: their keys sit beside the ones above in the JSON.
    #[serde(flatten)]
    pub parts: Parts,
}

/// The JSON keys of the scene itself (not of a part); a test checks the list.
const CORE_KEYS: &[&str] =
    &["name", "Lx", "Ly", "Lz", "Nx", "Ny", "Nz", "h", "dt", "rho", "mu", "scheme", "advection", "vc_w2", "cfl_limit", "threads"];

/// The keys that say which parts there are.
const PART_SWITCHES: &[&str] = &["structure", "pumping", "baffle", "dp", "mixing"];

/// Aliases accepted by [`Scene::set`] and in JSON, mapped to the JSON key.
const ALIASES: &[(&str, &str)] = &[
    ("frequency", "f"),
    ("amplitude", "a"),
    ("duty", "d"),
    ("radius", "R"),
    ("length", "L"),
    ("circle_r", "circle_R"),
    ("pressure_head", "dp"),
];

/// The JSON keys of a part, from its default value.
fn part_keys<T: Serialize + Default>() -> Vec<String> {
    match serde_json::to_value(T::default()) {
        Ok(Value::Object(m)) => m.keys().cloned().collect(),
        _ => Vec::new(),
    }
}

/// Every part's name and keys, in the order messages list them.
fn all_part_keys() -> Vec<(&'static str, Vec<String>)> {
    vec![
        ("tube", part_keys::<TubePart>()),
        ("circle", part_keys::<CirclePart>()),
        ("pumping", part_keys::<PumpingPart>()),
        ("baffle", part_keys::<BafflePart>()),
        ("load", part_keys::<LoadPart>()),
        ("mixing", part_keys::<MixingPart>()),
    ]
}

/// Takes a part's keys out of `map` and reads the part; a key of the wrong type
/// is named with its value.
fn take_part<T: Serialize + for<'de> Deserialize<'de> + Default>(map: &mut Map<String, Value>) -> Result<T, Error> {
    let mut own = Map::new();
    for k in part_keys::<T>() {
        if let Some(v) = map.remove(&k) {
            own.insert(k, v);
        }
    }
    serde_json::from_value::<T>(Value::Object(own.clone())).map_err(|e| {
        // find the culprit: the one key that alone does not read
        for (k, v) in &own {
            let mut one = Map::new();
            one.insert(k.clone(), v.clone());
            if serde_json::from_value::<T>(Value::Object(one)).is_err() {
                return Error::invalid(k, v, format!("a value of the key's type ({e})"));
            }
        }
        Error::Parse(e.to_string())
    })
}

fn switch_bool(map: &mut Map<String, Value>, key: &str) -> Result<bool, Error> {
    match map.remove(key) {
        None => Ok(false),
        Some(Value::Bool(b)) => Ok(b),
        Some(v) => Err(Error::invalid(key, v, "true or false")),
    }
}

impl Parts {
    /// The parts' names, in order (for messages and the state file).
    pub fn names(&self) -> Vec<&'static str> {
        let mut v = Vec::new();
        let has = [
            ("tube", self.tube.is_some()),
            ("circle", self.circle.is_some()),
            ("pumping", self.pumping.is_some()),
            ("baffle", self.baffle.is_some()),
            ("load", self.load.is_some()),
            ("mixing", self.mixing.is_some()),
        ];
        for (n, h) in has {
            if h {
                v.push(n);
            }
        }
        v
    }

    /// Reads the parts from the keys a scene's JSON has beside its own; every
    /// key must belong to one of the parts found.
    pub fn from_map(mut map: Map<String, Value>) -> Result<Parts, Error> {
        for (alias, key) in ALIASES {
            if let Some(v) = map.remove(*alias) {
                map.insert(key.to_string(), v);
            }
        }
        let structure = match map.remove("structure") {
            Some(v) => serde_json::from_value::<StructureKind>(v.clone())
                .map_err(|_| Error::invalid("structure", &v, "\"tube\" or \"circle\""))?,
            None => return Err(Error::invalid("structure", "(missing)", "\"tube\" or \"circle\"")),
        };
        let mut p = Parts::default();
        match structure {
            StructureKind::Tube => p.tube = Some(take_part(&mut map)?),
            StructureKind::Circle => p.circle = Some(take_part(&mut map)?),
        }
        // (`"pumping": "off"` is a pumping part whose targets stay at rest: the
        // forcing clock still runs, as in the reference implementation)
        if map.contains_key("pumping") {
            p.pumping = Some(take_part(&mut map)?);
        }
        if switch_bool(&mut map, "baffle")? {
            p.baffle = Some(take_part(&mut map)?);
        }
        if map.contains_key("dp") {
            p.load = Some(take_part(&mut map)?);
        }
        if switch_bool(&mut map, "mixing")? {
            p.mixing = Some(take_part(&mut map)?);
        }
        if let Some(key) = map.keys().next() {
            return Err(Parts::foreign_key(key, &p));
        }
        Ok(p)
    }

    /// The error for a key the scene's parts do not have.
    fn foreign_key(key: &str, p: &Parts) -> Error {
        let owner = all_part_keys().into_iter().find(|(_, keys)| keys.iter().any(|k| k == key)).map(|(n, _)| n);
        let how = match owner {
            Some("pumping") => "; add the pumping part with \"pumping\": \"raised_cosine\"".to_string(),
            Some("baffle") => "; add the baffle with \"baffle\": true".to_string(),
            Some("load") => "; a load needs the baffle (\"baffle\": true)".to_string(),
            Some("mixing") => "; add the tracers with \"mixing\": true".to_string(),
            Some(n) => format!("; it is a key of the {n}, which this scene does not have"),
            None => String::new(),
        };
        match owner {
            Some(n) => Error::UnknownKey {
                key: key.to_string(),
                known: format!("`{key}` belongs to the {n}, and this scene's parts are {}{how}", p.names().join(", ")),
            },
            None => Error::UnknownKey {
                key: key.to_string(),
                known: format!("this scene's parts are {}; keys: {}", p.names().join(", "), Scene::keys().join(", ")),
            },
        }
    }

    fn to_map(&self) -> Map<String, Value> {
        let mut m = Map::new();
        let mut merge = |v: Value| {
            if let Value::Object(o) = v {
                m.extend(o);
            }
        };
        if let Some(t) = &self.tube {
            merge(serde_json::json!({ "structure": "tube" }));
            merge(serde_json::to_value(t).unwrap_or_default());
        }
        if let Some(c) = &self.circle {
            merge(serde_json::json!({ "structure": "circle" }));
            merge(serde_json::to_value(c).unwrap_or_default());
        }
        if let Some(p) = &self.pumping {
            merge(serde_json::to_value(p).unwrap_or_default());
        }
        if let Some(b) = &self.baffle {
            merge(serde_json::json!({ "baffle": true }));
            merge(serde_json::to_value(b).unwrap_or_default());
        }
        if let Some(l) = &self.load {
            merge(serde_json::to_value(l).unwrap_or_default());
        }
        if let Some(x) = &self.mixing {
            merge(serde_json::json!({ "mixing": true }));
            merge(serde_json::to_value(x).unwrap_or_default());
        }
        m
    }
}

impl Serialize for Parts {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.to_map().serialize(s)
    }
}

impl<'de> Deserialize<'de> for Parts {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Parts, D::Error> {
        let map = Map::<String, Value>::deserialize(d)?;
        Parts::from_map(map).map_err(serde::de::Error::custom)
    }
}

impl Scene {
    /// The built-in scenes.
    pub fn builtin(name: &str) -> Result<Scene, Error> {
        match name {
            "paper" => Ok(Scene::paper()),
            "fast" => Ok(Scene::fast()),
            "circle" => Ok(Scene::circle()),
            "paper_loop" => Ok(Scene::paper_loop()),
            "fast_loop" => Ok(Scene::fast_loop()),
            _ => Err(Error::invalid("scene", name, format!("one of {} (or a JSON scene file)", Scene::BUILTIN.join(", ")))),
        }
    }

    pub const BUILTIN: [&'static str; 5] = ["paper", "fast", "circle", "paper_loop", "fast_loop"];

    /// Tables 1 and 2 of the paper.
    pub fn paper() -> Scene {
        Scene {
            name: "paper".into(),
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
            cfl_limit: 1.0,
            threads: 0,
            parts: Parts { tube: Some(TubePart::default()), pumping: Some(PumpingPart::default()), ..Parts::default() },
        }
    }

    /// Half the paper's resolution in every direction, for demos and tests.
    pub fn fast() -> Scene {
        let p = Scene::paper();
        Scene {
            name: "fast".into(),
            nx: 16,
            ny: 16,
            nz: 128,
            dt: 0.004,
            parts: Parts { tube: Some(TubePart { m1: 40, m2: 65, ..TubePart::default() }), ..p.parts.clone() },
            ..p
        }
    }

    /// The 2-D volume-conservation check of the paper's Fig. 2.
    pub fn circle() -> Scene {
        Scene {
            name: "circle".into(),
            lx: 2.0,
            ly: 2.0,
            lz: 2.0 / 128.0,
            nx: 128,
            ny: 128,
            nz: 1,
            dt: 1e-4,
            parts: Parts { circle: Some(CirclePart::default()), ..Parts::default() },
            ..Scene::paper()
        }
    }

    /// `s` sealed into a loop (METHOD.md section 9): the baffle (kappa_bf 4e5),
    /// a load at dp = 0 and momentum-conserving advection.
    fn sealed(s: Scene, name: &str) -> Scene {
        Scene {
            name: name.into(),
            advection: Advection::UpwindMomentumConserving,
            parts: Parts { baffle: Some(BafflePart::default()), load: Some(LoadPart::default()), ..s.parts.clone() },
            ..s
        }
    }

    /// The paper's tube in the sealed loop, for pump curves.
    pub fn paper_loop() -> Scene {
        Scene::sealed(Scene::paper(), "paper_loop")
    }

    /// `fast` in the sealed loop at dt = 0.0005 (the stiff baffle's tethers blow
    /// up at 0.004): for tests and demos; its flows are qualitative (METHOD.md 9).
    pub fn fast_loop() -> Scene {
        Scene { dt: 0.0005, ..Scene::sealed(Scene::fast(), "fast_loop") }
    }

    // --- the parts ---

    pub fn tube(&self) -> Option<&TubePart> {
        self.parts.tube.as_ref()
    }
    pub fn circle_part(&self) -> Option<&CirclePart> {
        self.parts.circle.as_ref()
    }
    pub fn pumping(&self) -> Option<&PumpingPart> {
        self.parts.pumping.as_ref()
    }
    pub fn baffle(&self) -> Option<&BafflePart> {
        self.parts.baffle.as_ref()
    }
    pub fn load_part(&self) -> Option<&LoadPart> {
        self.parts.load.as_ref()
    }
    pub fn mixing(&self) -> Option<&MixingPart> {
        self.parts.mixing.as_ref()
    }
    pub fn tube_mut(&mut self) -> Option<&mut TubePart> {
        self.parts.tube.as_mut()
    }

    /// Which structure the scene immerses.
    pub fn structure(&self) -> StructureKind {
        if self.parts.circle.is_some() {
            StructureKind::Circle
        } else {
            StructureKind::Tube
        }
    }

    /// The forcing the scene starts with; a scene without pumping has none
    /// ([`Forcing::NONE`]).
    pub fn forcing(&self) -> Forcing {
        match self.pumping() {
            Some(p) => Forcing::new(p.frequency, p.amplitude, p.duty),
            None => Forcing::NONE,
        }
    }

    /// Sets the forcing of the pumping part (if there is one), unchecked: see
    /// [`Scene::check_forcing`].
    pub fn put_forcing(&mut self, f: Forcing) {
        if let Some(p) = self.parts.pumping.as_mut() {
            (p.frequency, p.amplitude, p.duty) = (f.frequency, f.amplitude, f.duty);
        }
    }

    /// The pressure head, dyne/cm^2 (0 without a load).
    pub fn pressure_head(&self) -> f64 {
        self.load_part().map_or(0.0, |l| l.dp)
    }

    /// The baffle's plane, cm: z_b, or z_s + L/16 by default.
    pub fn baffle_z(&self) -> Option<f64> {
        let (b, t) = (self.baffle()?, self.tube()?);
        Some(b.z_b.unwrap_or((self.lz - t.length) / 2.0 + t.length / 16.0))
    }

    /// The same scene on a grid `factor` times finer (or coarser): Nx scaled,
    /// Ny and Nz the box over the new spacing (so h stays one spacing), tube
    /// points (M1, M2 - 1) scaled, the box and the physics kept. dt follows
    /// the stability law measured for the tube (docs/stability.md: bending
    /// sets the limit, dt_max ~ sqrt(h D^4) ~ h^2.5 at fixed D/h): finer grids
    /// take dt / factor^2.5, coarser ones dt / factor (accuracy, not stability,
    /// bounds those). A factor whose grid cannot hold the scene's structure is
    /// refused with the reason and the smallest factor that works.
    pub fn refined(&self, factor: f64) -> Result<Scene, Error> {
        if !(factor.is_finite() && factor > 0.0) {
            return Err(Error::invalid("refinement factor", factor, "a finite number > 0"));
        }
        let scale = |n: usize| ((n as f64) * factor).round().max(1.0) as usize;
        let mut s = self.clone();
        s.nx = scale(self.nx);
        let h = s.lx / s.nx as f64;
        let cells = |len: f64, key: &str| -> Result<usize, Error> {
            let n = (len / h).round();
            if (n * h - len).abs() > 1e-9 * len || n < 1.0 {
                return Err(Error::invalid(
                    "refinement factor",
                    factor,
                    format!("a factor whose spacing Lx/Nx = {h} cm divides {key} = {len} cm (Nx = {})", s.nx),
                ));
            }
            Ok(n as usize)
        };
        s.ny = cells(s.ly, "Ly")?;
        if self.nz == 1 {
            s.lz = h;
        } else {
            s.nz = cells(s.lz, "Lz")?;
        }
        if let (Some(t), Some(t0)) = (s.parts.tube.as_mut(), self.tube()) {
            t.m1 = scale(t0.m1).max(3);
            t.m2 = scale(t0.m2 - 1).max(2) + 1;
            // the wall's delta support (2h) must stay inside the box
            let max_h = (self.lx.min(self.ly) / 2.0 - t0.radius) / 2.0;
            if h >= max_h {
                let smallest = (self.lx / max_h).floor() as usize + 1;
                return Err(Error::invalid(
                    "refinement factor",
                    factor,
                    format!(
                        ">= {:.4} on scene {}: h = {h} cm is too coarse for the tube (R = {} needs R < Lx/2 - 2h, so Nx >= {smallest})",
                        smallest as f64 / self.nx as f64,
                        self.name,
                        t0.radius
                    ),
                ));
            }
        }
        s.dt = self.dt / if factor > 1.0 { factor.powf(2.5) } else { factor };
        s.h = None;
        s.validate()?;
        Ok(s)
    }

    /// The grid spacing, cm.
    pub fn spacing(&self) -> f64 {
        self.lx / self.nx as f64
    }

    /// Reads a scene from JSON; unknown keys, keys of parts the scene does not
    /// have, and invalid values are refused.
    pub fn from_json(text: &str) -> Result<Scene, Error> {
        let v: Value = serde_json::from_str(text).map_err(|e| Error::Parse(format!("scene JSON: {e}")))?;
        Scene::from_value(v)
    }

    /// Reads a scene in the independent reference implementation's format
    /// (`tests/data/golden*.json`), which writes every key of every part: keys
    /// of parts the scene does not have are dropped here (and only here), as are
    /// `"baffle": false` and the reference's `z_b: null`, which are its spellings
    /// of the defaults.
    pub fn from_reference_json(text: &str) -> Result<Scene, Error> {
        let v: Value = serde_json::from_str(text).map_err(|e| Error::Parse(format!("scene JSON: {e}")))?;
        let Value::Object(mut map) = v else { return Err(Error::Parse("a scene is a JSON object".into())) };
        let mut core = Map::new();
        for k in CORE_KEYS {
            if let Some(v) = map.remove(*k) {
                core.insert(k.to_string(), v);
            }
        }
        // the parts a key set names, and then each part's own keys only
        let structure = map.get("structure").cloned();
        let mut parts = Map::new();
        let mut wanted: Vec<&str> = match structure.as_ref().and_then(|v| v.as_str()) {
            Some("circle") => vec!["circle"],
            _ => vec!["tube"],
        };
        if map.contains_key("pumping") {
            wanted.push("pumping");
        }
        if map.get("baffle") == Some(&Value::Bool(true)) {
            wanted.extend(["baffle", "load"]);
        }
        if map.get("mixing") == Some(&Value::Bool(true)) {
            wanted.push("mixing");
        }
        for (name, keys) in all_part_keys() {
            if wanted.contains(&name) {
                for k in keys {
                    if let Some(v) = map.get(&k) {
                        parts.insert(k, v.clone());
                    }
                }
            }
        }
        for k in PART_SWITCHES {
            if let Some(v) = map.get(*k) {
                if *k != "dp" || wanted.contains(&"load") {
                    parts.insert(k.to_string(), v.clone());
                }
            }
        }
        core.extend(parts);
        Scene::from_value(Value::Object(core))
    }

    /// Reads a scene from a JSON value (see [`Scene::from_json`]).
    pub fn from_value(v: Value) -> Result<Scene, Error> {
        let Value::Object(map) = v else { return Err(Error::Parse("a scene is a JSON object".into())) };
        // The parts first, for a message that names the key (serde's flatten
        // would only pass on the text).
        let rest: Map<String, Value> =
            map.iter().filter(|(k, _)| !CORE_KEYS.contains(&k.as_str())).map(|(k, v)| (k.clone(), v.clone())).collect();
        Parts::from_map(rest)?;
        let s: Scene = serde_json::from_value(Value::Object(map.clone())).map_err(|e| {
            for k in CORE_KEYS {
                if let Some(v) = map.get(*k) {
                    let mut probe = match serde_json::to_value(Scene::paper()) {
                        Ok(Value::Object(m)) => m,
                        _ => Map::new(),
                    };
                    probe.insert(k.to_string(), v.clone());
                    if serde_json::from_value::<Scene>(Value::Object(probe)).is_err() {
                        return Error::invalid(k, v, format!("a value of the key's type ({e})"));
                    }
                }
            }
            Error::Parse(format!("scene JSON: {e}"))
        })?;
        s.validate()?;
        Ok(s)
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a scene always serialises")
    }

    /// Loads a built-in scene by name, a scene given as JSON text, or a JSON
    /// scene from a file path ([`SceneSource`]).
    pub fn load(name_or_path: &str) -> Result<Scene, Error> {
        match SceneSource::find(name_or_path, &[]) {
            Some(source) => source.read(name_or_path),
            None => Err(Error::invalid(
                "scene",
                name_or_path,
                format!("one of {}, a JSON scene file, or the scene's JSON text", Scene::BUILTIN.join(", ")),
            )),
        }
    }

    /// Every JSON key any scene can have: the scene's own, the switches, then
    /// each part's (for messages and `tubepump scene --keys`).
    pub fn keys() -> Vec<String> {
        let mut v: Vec<String> = CORE_KEYS.iter().chain(PART_SWITCHES).map(|k| k.to_string()).collect();
        for (_, keys) in all_part_keys() {
            for k in keys {
                if !v.contains(&k) {
                    v.push(k);
                }
            }
        }
        v
    }

    /// Each part's name and keys (`tubepump scene --keys`).
    pub fn keys_by_part() -> Vec<(&'static str, Vec<String>)> {
        let mut v = vec![("scene", CORE_KEYS.iter().chain(PART_SWITCHES).map(|k| k.to_string()).collect())];
        v.extend(all_part_keys());
        v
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
    /// together (Nx, Ny and Nz of a new grid; `baffle` and `kappa_bf`) goes
    /// through. On error the scene is left unchanged.
    pub fn set_many<K: AsRef<str>, V: AsRef<str>>(&mut self, changes: &[(K, V)]) -> Result<(), Error> {
        let mut map = match serde_json::to_value(&*self) {
            Ok(Value::Object(m)) => m,
            _ => unreachable!("a scene serialises to an object"),
        };
        let known = Scene::keys();
        for (key, value) in changes {
            let (key, value) = (key.as_ref(), value.as_ref());
            let key = Scene::canonical_key(key);
            if !known.iter().any(|k| k == key) {
                return Err(Error::UnknownKey {
                    key: key.to_string(),
                    known: format!("no scene has it; known keys: {}", known.join(", ")),
                });
            }
            let v: Value = serde_json::from_str(value).unwrap_or_else(|_| Value::String(value.to_string()));
            // switching a part off drops its keys with it
            let off = match key {
                "baffle" | "mixing" => v == Value::Bool(false),
                _ => false,
            };
            if off {
                if let Some((_, keys)) = all_part_keys().into_iter().find(|(n, _)| *n == key) {
                    for k in keys {
                        map.remove(&k);
                    }
                }
                if key == "baffle" {
                    map.remove("dp");
                }
            }
            map.insert(key.to_string(), v);
            // A changed grid or box makes a stored spacing stale: derive it anew.
            if key != "h" {
                map.remove("h");
            }
        }
        let s = Scene::from_value(Value::Object(map))?;
        *self = s;
        Ok(())
    }

    /// Checks every value against its allowed range (issue 2, item 7), and the
    /// sizes against [`Limits`] (issue 9, item 1).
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
            return Err(Error::invalid(
                if self.nx < 4 { "Nx" } else { "Ny" },
                self.nx.min(self.ny),
                ">= 4 (the delta function spans 4 nodes)",
            ));
        }
        if self.nz != 1 && self.nz < 4 {
            return Err(Error::invalid("Nz", self.nz, "1 (2-D) or >= 4"));
        }
        // sizes before anything is derived from them
        Limits::from_env().check(self)?;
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
        positive("cfl_limit", self.cfl_limit)?;
        let p = &self.parts;
        match (&p.tube, &p.circle) {
            (Some(_), Some(_)) | (None, None) => {
                return Err(Error::invalid("structure", p.names().join(", "), "exactly one of a tube and a circle"))
            }
            _ => {}
        }
        if let Some(t) = &p.tube {
            positive("R", t.radius)?;
            positive("L", t.length)?;
            non_negative("kappa_t", t.kappa_t)?;
            non_negative("kappa_s", t.kappa_s)?;
            non_negative("kappa_b", t.kappa_b)?;
            if t.m1 < 3 {
                return Err(Error::invalid("M1", t.m1, ">= 3 points around"));
            }
            if t.m2 < 3 {
                return Err(Error::invalid("M2", t.m2, ">= 3 rings along the axis"));
            }
            // The wall's delta support (2h) must stay inside the box.
            let room = self.lx.min(self.ly) / 2.0 - 2.0 * hx;
            if t.radius >= room {
                return Err(Error::invalid("R", t.radius, format!("< {room} (half the box width less the delta support 2h)")));
            }
            if t.length >= self.lz {
                return Err(Error::invalid("L", t.length, format!("< Lz = {}", self.lz)));
            }
            if self.nz == 1 {
                return Err(Error::invalid("Nz", self.nz, ">= 4 for a tube (Nz = 1 is the 2-D circle)"));
            }
            if t.area_subsamples == 0 {
                return Err(Error::invalid("area_subsamples", 0, ">= 1"));
            }
        }
        if let Some(c) = &p.circle {
            positive("circle_R", c.radius)?;
            non_negative("kappa_c", c.kappa_c)?;
            let room = self.lx.min(self.ly) / 2.0 - 2.0 * hx;
            if c.radius >= room {
                return Err(Error::invalid("circle_R", c.radius, format!("< {room}")));
            }
            if c.n != 0 && c.n < 3 {
                return Err(Error::invalid("circle_N", c.n, "0 (automatic) or >= 3"));
            }
        }
        if let Some(q) = &p.pumping {
            if p.tube.is_none() && q.kind != PumpingKind::Off {
                return Err(Error::invalid("pumping", format!("{:?}", q.kind), "off on a circle (the pumping squeezes a tube)"));
            }
            finite("pump_center_frac", q.pump_center_frac)?;
            if !(0.0..=1.0).contains(&q.pump_center_frac) {
                return Err(Error::invalid("pump_center_frac", q.pump_center_frac, "0 to 1"));
            }
            finite("pump_length_frac", q.pump_length_frac)?;
            if !(q.pump_length_frac > 0.0 && q.pump_length_frac <= 1.0) {
                return Err(Error::invalid("pump_length_frac", q.pump_length_frac, "above 0 up to 1"));
            }
        }
        self.check_forcing(self.forcing())?;
        if let Some(b) = &p.baffle {
            let Some(t) = &p.tube else {
                return Err(Error::invalid("baffle", true, "false on a circle (the baffle seals the box around a tube)"));
            };
            positive("kappa_bf", b.kappa_bf)?;
            let z_s = (self.lz - t.length) / 2.0;
            if let Some(z) = b.z_b {
                finite("z_b", z)?;
                if !(z >= z_s && z <= z_s + t.length) {
                    return Err(Error::invalid(
                        "z_b",
                        z,
                        format!(
                            "{z_s} to {} (the plane must cross the tube to seal round it; null = z_s + L/16)",
                            z_s + t.length
                        ),
                    ));
                }
            }
        }
        if let Some(l) = &p.load {
            if p.baffle.is_none() {
                return Err(Error::invalid("dp", l.dp, "only with a baffle (\"baffle\": true): without one a head only pushes the whole box against the tube's tethers"));
            }
            self.check_pressure_head(l.dp)?;
        }
        if let Some(m) = &p.mixing {
            for (q, &c) in m.mixing_cells.iter().enumerate() {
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

    /// Checks a forcing for this scene (the amplitude is bounded by its tube's
    /// radius) without applying it.
    pub fn check_forcing(&self, f: Forcing) -> Result<(), Error> {
        f.check(self.tube().map(|t| t.radius))
    }

    /// The largest pressure head a scene takes, dyne/cm^2 (about 150 mmHg:
    /// arterial pressures, which a circulation model may hand the pump; the
    /// pump itself makes some 40 dyne/cm^2, METHOD.md 9).
    pub const MAX_PRESSURE_HEAD: f64 = 2e4;

    /// Checks a pressure head (dyne/cm^2): finite, within +-MAX_PRESSURE_HEAD,
    /// and nonzero only with a baffle.
    pub fn check_pressure_head(&self, dp: f64) -> Result<(), Error> {
        if !(dp.is_finite() && dp.abs() <= Scene::MAX_PRESSURE_HEAD) {
            return Err(Error::invalid(
                "dp",
                dp,
                format!("-{m} to {m} dyne/cm^2 (about +-150 mmHg)", m = Scene::MAX_PRESSURE_HEAD),
            ));
        }
        if dp != 0.0 && self.baffle().is_none() {
            return Err(Error::invalid(
                "dp",
                dp,
                format!(
                    "0 on scene {}, which has no baffle: a pressure head needs the sealed loop (a scene with \"baffle\": true, e.g. paper_loop or fast_loop); in an open box it only pushes the whole box against the tube's tethers",
                    self.name
                ),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests;
