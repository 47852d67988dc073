//! Adds the folder mujoco-rs links libmujoco.so from (`MUJOCO_DYNAMIC_LINK_DIR`, set by the
//! repository's .cargo/config.toml to the folder scripts/install-deps.sh fills) as an rpath
//! of the tests, examples and binaries of the crates that run it (pushbench-arms, the
//! `pushbench` binary, the harness, the demos crate and the Python extension use this
//! script), so they run without `LD_LIBRARY_PATH`.

fn main() {
    println!("cargo::rerun-if-env-changed=MUJOCO_DYNAMIC_LINK_DIR");
    if let Ok(dir) = std::env::var("MUJOCO_DYNAMIC_LINK_DIR") {
        println!("cargo::rustc-link-arg=-Wl,-rpath,{dir}");
    }
}
