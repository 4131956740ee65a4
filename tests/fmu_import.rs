//! TubePump.fmu loaded by another importer: the `fmi` crate (jondo2010/rust-fmi)
//! instantiates the FMU, initializes the `fast` scene and steps it.
//!
//! Two FMUs are tried: one assembled here from the library this test run built
//! (so the test always runs, and always on the current code), and
//! build/TubePump.fmu from scripts/build_fmu.sh when it exists (the packaged one).

use std::ffi::CString;
use std::path::{Path, PathBuf};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::FmiImport;
use tubepump::model::Var;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The cdylib of this build: target/<profile>/deps/libtubepump.so, which `cargo
/// test` rebuilds (the copy in target/<profile>/ is only refreshed by `cargo build`).
fn built_library() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let deps = exe.parent().unwrap();
    let name = format!("{}tubepump{}", std::env::consts::DLL_PREFIX, std::env::consts::DLL_SUFFIX);
    for dir in [deps, deps.parent().unwrap()] {
        let p = dir.join(&name);
        if p.is_file() {
            return p;
        }
    }
    panic!("no {name} next to {}: cargo builds the cdylib with the tests", deps.display());
}

/// An unpacked FMU: modelDescription.xml, binaries/linux64/TubePump.so, resources/.
fn assemble(library: &Path) -> Fmi2Import {
    let dir = tempfile::tempdir().unwrap();
    let xml = std::fs::read_to_string(Path::new(ROOT).join("modelDescription/modelDescription.xml")).unwrap();
    std::fs::write(dir.path().join("modelDescription.xml"), &xml).unwrap();
    let bin = dir.path().join("binaries").join("linux64");
    std::fs::create_dir_all(&bin).unwrap();
    std::fs::copy(library, bin.join(format!("TubePump{}", std::env::consts::DLL_SUFFIX))).unwrap();
    let res = dir.path().join("resources");
    std::fs::create_dir_all(&res).unwrap();
    std::fs::write(res.join("fast.json"), tubepump::Scene::fast().to_json()).unwrap();
    Fmi2Import::new(dir, &xml).unwrap()
}

fn vr(v: Var) -> u32 {
    v.info().value_reference
}

/// Instantiates, initializes `scene` (a name the FMU resolves), steps `n` times.
fn step_fast(import: &Fmi2Import, scene: &str, n: usize) -> (Vec<f64>, Vec<f64>) {
    assert_eq!(import.model_description().model_name, "TubePump");
    let mut inst = import.instantiate_cs("pump", false, true).expect("fmi2Instantiate");
    assert_eq!(inst.get_version(), "2.0");
    inst.set_string(&[vr(Var::Scene)], &[CString::new(scene).unwrap()]).unwrap();
    inst.set_integer(&[vr(Var::Threads)], &[1]).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let (mut flow, mut wall) = (Vec::new(), Vec::new());
    let mut t = 0.0;
    for _ in 0..n {
        inst.do_step(t, 0.02, true).expect("fmi2DoStep");
        t += 0.02;
        let mut out = [0.0; 2];
        inst.get_real(&[vr(Var::NetFlow), vr(Var::WallDisplacement)], &mut out).unwrap();
        flow.push(out[0]);
        wall.push(out[1]);
    }
    let mut substeps = [0];
    inst.get_integer(&[vr(Var::Substeps)], &mut substeps).unwrap();
    assert_eq!(substeps[0], 5, "0.02 s in substeps of the fast scene's 0.004 s");
    // a refused input: fmi2Discard, the run goes on
    assert!(inst.set_real(&[vr(Var::Frequency)], &[99.0]).is_err());
    inst.do_step(t, 0.02, true).expect("a refused input leaves the instance usable");
    assert!(inst.last_successful_time().unwrap() > t);
    inst.terminate().unwrap();
    (flow, wall)
}

#[test]
fn fmi_crate_importer_steps_the_assembled_fmu() {
    let import = assemble(&built_library());
    let (flow, wall) = step_fast(&import, "fast", 10);
    assert!(flow.iter().chain(&wall).all(|x| x.is_finite()));
    assert!(flow.iter().any(|q| q.abs() > 0.0), "the pump moves fluid: {flow:?}");
    assert!(wall.iter().any(|w| w.abs() > 0.0), "the wall moves: {wall:?}");
    // the same scene read from the FMU's resources folder gives the same run
    let (flow2, wall2) = step_fast(&import, "fast.json", 10);
    assert_eq!((flow2, wall2), (flow, wall));
}

#[test]
fn fmi_crate_importer_loads_the_packaged_fmu() {
    let fmu = Path::new(ROOT).join("build/TubePump.fmu");
    if !fmu.is_file() {
        eprintln!("build/TubePump.fmu not built yet (scripts/build_fmu.sh): only the assembled FMU was tried");
        return;
    }
    let import: Fmi2Import = fmi::import::from_path(&fmu).expect("fmi crate reads TubePump.fmu");
    let (flow, wall) = step_fast(&import, "fast", 5);
    assert!(flow.iter().chain(&wall).all(|x| x.is_finite()));
}

#[test]
fn fmi_crate_importer_is_refused_a_wrong_guid() {
    let dir = tempfile::tempdir().unwrap();
    let xml = std::fs::read_to_string(Path::new(ROOT).join("modelDescription/modelDescription.xml"))
        .unwrap()
        .replace(tubepump::model::table::GUID, "{00000000-0000-0000-0000-000000000000}");
    std::fs::write(dir.path().join("modelDescription.xml"), &xml).unwrap();
    let bin = dir.path().join("binaries").join("linux64");
    std::fs::create_dir_all(&bin).unwrap();
    std::fs::copy(built_library(), bin.join(format!("TubePump{}", std::env::consts::DLL_SUFFIX))).unwrap();
    let import = Fmi2Import::new(dir, &xml).unwrap();
    assert!(import.instantiate_cs("pump", false, false).is_err());
}
