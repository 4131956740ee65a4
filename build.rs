//! Generates the binding of TubePump's variables from
//! `modelDescription/modelDescription.xml`, the single source of truth, with the
//! generic layer's generator (`fmi2_layer::codegen`): `$OUT_DIR/model_description.rs`,
//! included by `src/model.rs`.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");

    // Rayon worker threads of a finished instance may still be winding down when an
    // importer unloads the library (fmpy calls dlclose right after fmi2FreeInstance):
    // keep the code mapped for the life of the process.
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!("cargo:rustc-cdylib-link-arg=-Wl,-z,nodelete");
    }

    fmi2_layer::codegen::build_script("modelDescription/modelDescription.xml");
}
