//! The accuracy report as Markdown (what `pushbench perception` prints).

use super::AccuracyReport;
use crate::world::Embodiment;

impl AccuracyReport {
    /// The report as a Markdown table (errors in world px and degrees).
    pub fn markdown(&self) -> String {
        let mut s = String::new();
        if self.embodiment != Embodiment::Planar {
            s.push_str(&format!(
                "The {} world's calibrated perspective camera (the arm occludes the block and the tip).\n",
                self.embodiment.name()
            ));
        }
        if self.embodiment == Embodiment::Planar {
            s += &format!(
                "Perception accuracy at {0}×{0} ({1} visibility); errors in arena px (1 px at {0} = {2:.2} arena px) and degrees.\n\n",
                self.size_px,
                self.visibility.name(),
                512.0 / self.size_px as f64
            );
        } else {
            s += &format!(
                "Perception accuracy at {0}×{0} ({1} visibility); errors in arena px (= mm on the table) and degrees.\n\n",
                self.size_px,
                self.visibility.name(),
            );
        }
        s.push_str("| shape | sym | frames | contact | median px | p99 px | max px | median ° | p99 ° | max ° | contact median px | contact p99 px | contact median ° | contact p99 ° | pusher median px | pusher p99 px | searches | failures |\n");
        s.push_str("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
        for r in &self.rows {
            let a = &r.all;
            let c = &r.contact;
            s.push_str(&format!(
                "| {} | {} | {} | {} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {} | {} |\n",
                r.name, r.symmetry_order, a.frames, c.frames, a.median_px, a.p99_px, a.max_px,
                a.median_deg, a.p99_deg, a.max_deg, c.median_px, c.p99_px, c.median_deg,
                c.p99_deg, a.pusher_median_px, a.pusher_p99_px, r.searches, r.failures
            ));
        }
        if self.rows.iter().any(|r| r.shape.is_some()) {
            s.push_str("\nShape recovery (blind): outline distance from the true polygon, from the first frame and at the end of the episode (rebuilt from every tracked frame).\n\n| shape | first IoU | first mean px | first max px | final IoU | final mean px | final max px | failed |\n|---|---|---|---|---|---|---|---|\n");
            for r in &self.rows {
                if let (Some(q), Some(f)) = (r.shape, r.shape_final) {
                    s.push_str(&format!(
                        "| {} | {:.3} | {:.2} | {:.2} | {:.3} | {:.2} | {:.2} | {} |\n",
                        r.name, q.iou, q.mean_px, q.max_px, f.iou, f.mean_px, f.max_px, q.failures
                    ));
                }
            }
        }
        if self.embodiment != Embodiment::Planar {
            s.push_str("\nCoasted frames (the block mostly hidden: estimate held by the prediction), measured against the truth.\n\n| shape | coasted | median px | p99 px | max px | median ° | p99 ° | max ° |\n|---|---|---|---|---|---|---|---|\n");
            for r in &self.rows {
                let c = &r.coasted;
                s.push_str(&format!(
                    "| {} | {} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} |\n",
                    r.name,
                    c.frames,
                    c.median_px,
                    c.p99_px,
                    c.max_px,
                    c.median_deg,
                    c.p99_deg,
                    c.max_deg
                ));
            }
            let c = &self.overall_coasted;
            s.push_str(&format!(
                "\nCoasted overall: {} frames, position median {:.2} / p99 {:.2} px, angle median {:.2} / p99 {:.2}°.\n",
                c.frames, c.median_px, c.p99_px, c.median_deg, c.p99_deg
            ));
        }
        let o = &self.overall;
        s.push_str(&format!(
            "\nOverall: {} frames, position median {:.2} / p99 {:.2} px, angle median {:.2} / p99 {:.2}°, pusher median {:.2} / p99 {:.2} px.\n",
            o.frames, o.median_px, o.p99_px, o.median_deg, o.p99_deg, o.pusher_median_px, o.pusher_p99_px
        ));
        s.push_str(&format!(
            "Latency per frame: mean {:.3} ms, p99 {:.3} ms (first frame with calibration: {:.1} ms).\n",
            self.latency_mean_ms, self.latency_p99_ms, self.first_frame_mean_ms
        ));
        s.push_str(&format!(
            "Motion model after adaptation: pusher lag a = {:.3}, b = {:.3}; follow gain {:.2}; prediction error median: pusher {:.2} px, block {:.2} px.\n",
            self.lag_coef_mean[0],
            self.lag_coef_mean[1],
            self.follow_gain_mean,
            self.pusher_prediction_median_px,
            self.block_prediction_median_px
        ));
        s
    }
}
