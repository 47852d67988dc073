//! Costs of an arm's live frame, stage by stage: the arm step, the overview view's and the
//! camera's rendering, and each lossless encoding the page could take (raw RGB in base64,
//! PNG at each filter and compression; the live frames use PNG Fast Sub), with sizes. Prints a
//! table of means over a Franka Push-T episode driven toward moving targets (one thread).
//! The browser's side (decode, draw) is measured by the browser test (docs/serve.md).
//!
//! `cargo bench -p pushbench-serve --bench arm_frames`

use std::hint::black_box;
use std::time::Instant;

use base64::Engine;
use image::ImageEncoder;
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use pushbench_harness::{Embodiment, World, step_world};
use pushbench_serve::episode::CAMERA_SIZE_PX;
use pushbench_serve::view::{VIEW_PX, png_data_url};
use pushbench_sim::env::{EnvConfig, Task};
use pushbench_sim::render::Rgb8Image;

/// Control steps timed.
const STEPS: usize = 40;

/// An encoding of a frame into the text the page receives.
type Encode = Box<dyn Fn(&Rgb8Image) -> String>;

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

fn png_url(img: &Rgb8Image, c: CompressionType, f: FilterType) -> String {
    let mut png = Vec::new();
    PngEncoder::new_with_quality(&mut png, c, f)
        .write_image(
            &img.data,
            img.width as u32,
            img.height as u32,
            image::ExtendedColorType::Rgb8,
        )
        .unwrap();
    base64::engine::general_purpose::STANDARD.encode(png)
}

/// Mean time (ms) and size (bytes) of `encode` over `frames`.
fn encoding(frames: &[Rgb8Image], encode: &dyn Fn(&Rgb8Image) -> String) -> (f64, usize) {
    let (mut t_ms, mut bytes) = (0.0, 0);
    for f in frames {
        let t = Instant::now();
        bytes += black_box(encode(f)).len();
        t_ms += ms(t);
    }
    (t_ms / frames.len() as f64, bytes / frames.len())
}

fn main() {
    let mut world = World::new(Embodiment::Franka, EnvConfig::benchmark(Task::PushT)).unwrap();
    world.reset(0).unwrap();
    let (mut step_ms, mut view_ms, mut cam_ms) = (0.0, 0.0, 0.0);
    let (mut views, mut cams) = (Vec::new(), Vec::new());
    for k in 0..STEPS {
        let a = [200.0 + 4.0 * k as f64, 300.0 - 2.0 * k as f64];
        let t = Instant::now();
        black_box(step_world(&mut world, a).unwrap());
        step_ms += ms(t);
        let t = Instant::now();
        views.push(world.figure_frame(VIEW_PX));
        view_ms += ms(t);
        let t = Instant::now();
        cams.push(world.observation_frame(CAMERA_SIZE_PX));
        cam_ms += ms(t);
    }
    let n = STEPS as f64;
    println!("stage, mean of {STEPS} (ms; bytes) | view {VIEW_PX}² | camera {CAMERA_SIZE_PX}²");
    println!("arm step                       | {:>9.2} |", step_ms / n);
    println!(
        "render                         | {:>9.2} | {:>9.2}",
        view_ms / n,
        cam_ms / n
    );
    let mut rows: Vec<(String, Encode)> = vec![(
        "raw RGB, base64".into(),
        Box::new(|f| base64::engine::general_purpose::STANDARD.encode(&f.data)),
    )];
    for (cname, c) in [
        ("Fast", CompressionType::Fast),
        ("Default", CompressionType::Default),
    ] {
        for (fname, f) in [
            ("NoFilter", FilterType::NoFilter),
            ("Sub", FilterType::Sub),
            ("Up", FilterType::Up),
            ("Paeth", FilterType::Paeth),
            ("Adaptive", FilterType::Adaptive),
        ] {
            rows.push((
                format!("PNG {cname} {fname}, base64"),
                Box::new(move |img| png_url(img, c, f)),
            ));
        }
    }
    rows.push((
        "the live frames' (PNG Fast Sub)".into(),
        Box::new(|f| png_data_url(f).unwrap()),
    ));
    for (name, encode) in &rows {
        let (tv, sv) = encoding(&views, encode.as_ref());
        let (tc, sc) = encoding(&cams, encode.as_ref());
        println!("{name:<30} | {tv:>9.2} | {tc:>9.2}   ({sv} / {sc} B)");
    }
}
