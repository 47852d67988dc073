//! `pushbench serve`: the local web app (play, record, watch, browse), from the
//! `pushbench-serve` crate; this file only maps the command line onto its configuration.

use std::io::Write;
use std::net::IpAddr;
use std::path::PathBuf;

use anyhow::Context;
use pushbench_serve::config::{DEFAULT_PORT, DEFAULT_RECORD_ROOT, ServeConfig};

/// `pushbench serve` options.
#[derive(Debug, clap::Args)]
pub struct ServeArgs {
    /// Port to listen on (0 picks a free one).
    #[arg(long, default_value_t = DEFAULT_PORT)]
    pub port: u16,
    /// Address to listen on. Loopback by default; anything else exposes the app (play,
    /// recording, the listed controllers, the run folder) to the network, unauthenticated.
    #[arg(long, default_value = "127.0.0.1")]
    pub host: IpAddr,
    /// An `eval --out` folder to browse (results table, tiles, replayable episodes).
    #[arg(long, value_name = "DIR")]
    pub run: Option<PathBuf>,
    /// Folder the page's datasets are written under (the page names a dataset, never a path).
    #[arg(long, value_name = "DIR", default_value = DEFAULT_RECORD_ROOT)]
    pub record_root: PathBuf,
    /// An external controller the page may start in Watch (repeatable): ext:"CMD ARGS".
    #[arg(long = "controller", value_name = "ext:CMD")]
    pub controllers: Vec<String>,
    /// Open the page in the default browser.
    #[arg(long)]
    pub open: bool,
}

/// Runs the server until interrupted.
pub fn run(args: &ServeArgs) -> anyhow::Result<()> {
    let cfg = ServeConfig {
        host: args.host,
        port: args.port,
        run_dir: args.run.clone(),
        record_root: args.record_root.clone(),
        ext_controllers: args.controllers.clone(),
        ..ServeConfig::default()
    };
    if let Some(warning) = cfg.exposure_warning() {
        eprintln!("pushbench: {warning}");
    }
    let open = args.open;
    pushbench_serve::serve_blocking(cfg, |addr| {
        let url = pushbench_serve::page_url(addr);
        println!("pushbench serve: listening on {url} (Ctrl-C stops it)");
        let _ = std::io::stdout().flush();
        if open && let Err(e) = pushbench_serve::open_in_browser(&url) {
            eprintln!("pushbench: {e}");
        }
    })
    .context("pushbench serve")
}
