//! The text report of a run: the paper's table (Success, Mean steps, Mean pushes,
//! Coverage), a per-letter table for the alphabet, failures and timing.

use std::fmt::Write;

use pushbench_sim::perturb::WorldKind;

use super::metrics::Metrics;
use super::summary::Summary;

/// A latency with a readable unit: ms, or µs below 0.01 ms.
fn latency(v: Option<f64>) -> String {
    match v {
        None => "-".into(),
        Some(ms) if ms < 0.01 => format!("{:.2} µs", ms * 1e3),
        Some(ms) => format!("{ms:.3} ms"),
    }
}

fn pct(v: Option<f64>) -> String {
    v.map_or("-".into(), |v| format!("{:.1}%", 100.0 * v))
}

fn num(v: Option<f64>, decimals: usize) -> String {
    v.map_or("-".into(), |v| format!("{v:.decimals$}"))
}

/// One table row: name, episodes, success, mean steps, mean pushes, coverage, mean steps (all).
fn row(name: &str, m: &Metrics) -> [String; 7] {
    [
        name.to_string(),
        m.episodes.to_string(),
        pct(m.success_rate),
        num(m.mean_steps, 1),
        num(m.mean_pushes, 2),
        pct(m.mean_coverage),
        num(m.mean_steps_all, 1),
    ]
}

/// A Markdown-style table with right-aligned numeric columns.
fn table(header: &[&str; 7], rows: &[[String; 7]]) -> String {
    let widths: Vec<usize> = (0..7)
        .map(|c| {
            rows.iter()
                .map(|r| r[c].chars().count())
                .chain([header[c].len()])
                .max()
                .unwrap_or(0)
        })
        .collect();
    let mut out = String::new();
    let line = |cells: &[String], out: &mut String| {
        let parts: Vec<String> = cells
            .iter()
            .enumerate()
            .map(|(c, s)| {
                if c == 0 {
                    format!("{s:<w$}", w = widths[c])
                } else {
                    format!("{s:>w$}", w = widths[c])
                }
            })
            .collect();
        let _ = writeln!(out, "| {} |", parts.join(" | "));
    };
    line(&header.map(str::to_string), &mut out);
    let rule: Vec<String> = widths
        .iter()
        .enumerate()
        .map(|(c, w)| {
            if c == 0 {
                "-".repeat(w + 2)
            } else {
                format!("{}:", "-".repeat(w + 1))
            }
        })
        .collect();
    let _ = writeln!(out, "|{}|", rule.join("|"));
    for r in rows {
        line(r, &mut out);
    }
    out
}

/// The full text report.
pub fn render(s: &Summary) -> String {
    let c = &s.config;
    let mut out = String::new();
    let what = if c.task == "alphabet" {
        format!("Push-Alphabet ({} letters)", c.letters.len())
    } else {
        "Push-T".to_string()
    };
    let _ = writeln!(
        out,
        "{what}, seeds {}, {} episodes, controller {} ({} obs, {} visibility{}), step limit {}",
        c.seeds,
        s.episodes,
        c.controller,
        c.obs,
        c.visibility,
        if c.random_goal { ", random goals" } else { "" },
        c.max_steps
    );
    if c.world != WorldKind::Nominal || !c.perturb.is_empty() {
        let fixed = if c.perturb.is_empty() {
            String::new()
        } else {
            format!(", fixed {}", c.perturb)
        };
        let _ = writeln!(out, "World: {}{fixed}", c.world.name());
    }
    let _ = writeln!(out);
    let header = [
        "Policy",
        "Episodes",
        "Success",
        "Mean steps",
        "Mean pushes",
        "Coverage",
        "Steps (all)",
    ];
    out.push_str(&table(&header, &[row(&c.controller, &s.metrics())]));
    if !s.by_letter.is_empty() {
        let _ = writeln!(out);
        let rows: Vec<[String; 7]> = s.by_letter.iter().map(|(l, m)| row(l, m)).collect();
        let mut h = header;
        h[0] = "Letter";
        out.push_str(&table(&h, &rows));
    }
    let _ = writeln!(out);
    let _ = writeln!(
        out,
        "Mean steps and pushes are over successful episodes; Steps (all) and Coverage over all."
    );
    if !s.failures.is_empty() {
        let parts: Vec<String> = s.failures.iter().map(|(k, n)| format!("{k} {n}")).collect();
        let _ = writeln!(out, "Failures: {}", parts.join(", "));
    }
    let _ = writeln!(
        out,
        "Wall time {:.2} s on {} jobs, {:.0} simulated steps/s; act latency p50 {}, p99 {}; \
         act CPU time (one core) p50 {}, p99 {} ({} after each episode's first act)",
        s.wall_s,
        c.jobs,
        s.sim_steps_per_s,
        latency(s.act_ms_p50),
        latency(s.act_ms_p99),
        latency(s.act_cpu_ms_p50),
        latency(s.act_cpu_ms_p99),
        latency(s.act_cpu_ms_p99_after_first)
    );
    out
}
