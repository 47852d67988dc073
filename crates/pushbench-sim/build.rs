//! Builds Chipmunk2D 7.0.3, gym_pusht's physics engine, from Debian's source package and links it
//! statically.
//!
//! `scripts/install-deps.sh` unpacks the source (`apt-get source chipmunk`, Debian's patches
//! applied) into `third_party/chipmunk` (git-ignored); `CHIPMUNK_SRC_DIR` points elsewhere. Every
//! `src/*.c` is compiled as Chipmunk's CMake build does (`-std=gnu99`), with Debian's
//! floating-point-relevant flags (no `-ffast-math`, no `-march`: SSE2 double arithmetic without
//! fused multiply-adds, so results are bit-identical to Debian's `libchipmunk`) plus `-DNDEBUG`,
//! which drops the debug build's per-body sanity checks and soft assertions (Debian's binary
//! package is built without it). The files a step runs through are one `-O3` translation unit
//! ([`UNITY_FILES`]) that starts with `csrc/chipmunk_math.h`, exact shortcuts for the libm calls
//! of every substep. The objects are position-independent, so the same static archive serves
//! the `pushbench` binary and the Python extension.
//!
//! Without the source, the build falls back to Debian's `libchipmunk.so` (`libchipmunk-dev`, the
//! debug build: ~62k instructions a state step against ~45k) with a warning, or fails with how to
//! get either.

use std::path::{Path, PathBuf};

/// The Chipmunk release the gym_pusht fixtures match (pymunk 6's bundled engine).
const VERSION: &str = "7.0.3";

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-env-changed=CHIPMUNK_SRC_DIR");
    println!("cargo:rerun-if-env-changed=CHIPMUNK_LIB_DIR");
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("set by cargo"));
    let src_dir = std::env::var_os("CHIPMUNK_SRC_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| manifest.join("../../third_party/chipmunk"));
    let header = src_dir.join("include/chipmunk/chipmunk.h");
    println!("cargo:rerun-if-changed={}", header.display());
    if header.exists() {
        build_from_source(&src_dir, &header);
    } else {
        link_system_library(&src_dir);
    }
}

/// Compiles `src_dir/src/*.c` into a static `libchipmunk.a` and links it.
fn build_from_source(src_dir: &Path, header: &Path) {
    let declared = declared_version(header);
    if declared != VERSION {
        panic!(
            "{} declares Chipmunk {declared}, not {VERSION}: rerun scripts/install-deps.sh",
            header.display()
        );
    }
    let mut sources: Vec<PathBuf> = std::fs::read_dir(src_dir.join("src"))
        .unwrap_or_else(|e| panic!("cannot list {}/src: {e}", src_dir.display()))
        .map(|entry| entry.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "c"))
        .collect();
    sources.sort();
    for s in &sources {
        println!("cargo:rerun-if-changed={}", s.display());
    }
    let (unity, rest) = unity_source(&sources);
    let mut build = cc::Build::new();
    build
        .file(unity)
        .files(&rest)
        .include(src_dir.join("include"))
        .std("gnu99")
        .opt_level(3)
        .debug(false)
        .pic(true)
        .define("NDEBUG", None)
        // Calls inside Chipmunk bind locally, so small functions (cpBodyGetType, cpvlength…)
        // are inlined despite -fPIC; only code generation changes, not the arithmetic.
        .flag("-fvisibility=hidden")
        .flag("-fno-semantic-interposition")
        .warnings(false);
    build.compile("chipmunk");
    println!("cargo:rustc-link-lib=dylib=m");
    println!("cargo:rustc-link-lib=dylib=pthread");
}

/// Chipmunk's files on the stepping path (space, bodies, shapes, collision, arbiters, the
/// bounding-box tree and hash set): compiled as one translation unit so the compiler can inline
/// across them (`cpBodyGetType`, `cpShapeCacheBB`, the arbiter's body updates…), which a
/// file-by-file build cannot. The joints and the unused spatial indices define static helpers of
/// the same names (`preStep`, `klass`…), so they stay separate files.
const UNITY_FILES: [&str; 15] = [
    "chipmunk.c",
    "cpArbiter.c",
    "cpArray.c",
    "cpBBTree.c",
    "cpBody.c",
    "cpCollision.c",
    "cpHashSet.c",
    "cpPolyShape.c",
    "cpShape.c",
    "cpSpace.c",
    "cpSpaceComponent.c",
    "cpSpaceDebug.c",
    "cpSpaceQuery.c",
    "cpSpaceStep.c",
    "cpSpatialIndex.c",
];

/// Writes `OUT_DIR/chipmunk_unity.c`, which includes the [`UNITY_FILES`] among `sources`, and
/// returns it with the sources it does not include.
///
/// Inlining changes only code generation: without `-ffast-math` and with x86-64's SSE2 (no fused
/// multiply-add) every floating-point operation is still the same IEEE operation in the same
/// order, so results stay bit-identical to Debian's `libchipmunk`.
fn unity_source(sources: &[PathBuf]) -> (PathBuf, Vec<PathBuf>) {
    let (unity, rest): (Vec<&PathBuf>, Vec<&PathBuf>) = sources.iter().partition(|p| {
        p.file_name()
            .and_then(|n| n.to_str())
            .is_some_and(|n| UNITY_FILES.contains(&n))
    });
    assert_eq!(
        unity.len(),
        UNITY_FILES.len(),
        "Chipmunk's src/ lacks some of {UNITY_FILES:?}: rerun scripts/install-deps.sh"
    );
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("set by cargo"));
    let math = manifest.join("csrc/chipmunk_math.h");
    println!("cargo:rerun-if-changed={}", math.display());
    let text: String = std::iter::once(&math)
        .chain(unity.iter().copied())
        .map(|p| format!("#include \"{}\"\n", p.display()))
        .collect();
    let out =
        PathBuf::from(std::env::var("OUT_DIR").expect("set by cargo")).join("chipmunk_unity.c");
    std::fs::write(&out, text).unwrap_or_else(|e| panic!("cannot write {}: {e}", out.display()));
    (out, rest.into_iter().cloned().collect())
}

/// `CP_VERSION_MAJOR.MINOR.RELEASE` as `chipmunk.h` defines them.
fn declared_version(header: &Path) -> String {
    let text = std::fs::read_to_string(header)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", header.display()));
    ["MAJOR", "MINOR", "RELEASE"]
        .iter()
        .map(|part| {
            let key = format!("#define CP_VERSION_{part} ");
            text.lines()
                .find_map(|l| l.strip_prefix(&key))
                .map(|v| v.trim().to_string())
                .unwrap_or_else(|| "?".to_string())
        })
        .collect::<Vec<_>>()
        .join(".")
}

/// Links Debian's shared `libchipmunk` (a debug build) when the source is missing.
fn link_system_library(src_dir: &Path) {
    let dir = std::env::var("CHIPMUNK_LIB_DIR")
        .unwrap_or_else(|_| "/usr/lib/x86_64-linux-gnu".to_string());
    if !Path::new(&dir).join("libchipmunk.so").exists() {
        panic!(
            "Chipmunk2D {VERSION} source not found in {}: run scripts/install-deps.sh \
             (or set CHIPMUNK_SRC_DIR, or install libchipmunk-dev / set CHIPMUNK_LIB_DIR)",
            src_dir.display()
        );
    }
    println!(
        "cargo:warning=Chipmunk source not found in {}: linking Debian's debug-build \
         libchipmunk.so from {dir} (slower; run scripts/install-deps.sh)",
        src_dir.display()
    );
    println!("cargo:rustc-link-search=native={dir}");
    println!("cargo:rustc-link-lib=dylib=chipmunk");
}
