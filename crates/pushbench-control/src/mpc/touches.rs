//! Candidate contacts: where the pusher disc can touch the letter, sampled densely.
//!
//! The disc centre of a touching pusher lies on the letter's outline offset by the radius
//! (the boundary of the configuration-space obstacle): along each edge, shifted out by the
//! edge normal, and around each convex corner, on a circle about the corner. Samples whose
//! disc would overlap the letter elsewhere (inside concave notches narrower than the disc, or
//! hole walls of holes too small for it) are dropped, so every remaining contact is one the
//! pusher can actually make. Samples are ordered along each ring, so neighbours are the
//! places the pusher can slide to without leaving the surface.

use pushbench_planar::geometry::{Point, add, cross, dot, norm, rotate, scale, sub};
use pushbench_planar::polygon::{Polygon, closest_on_segment};

/// Spacing of samples along the disc-centre path, px.
pub const SAMPLE_SPACING_PX: f64 = 2.0;

/// One place where the pusher disc touches the letter, body frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Disc centre when touching, px.
    pub center: Point,
    /// The touched boundary point, px.
    pub point: Point,
    /// Outward unit normal at the touch (from `point` toward `center`).
    pub normal: Point,
    /// Ring of the touched boundary (0 = exterior, `i` = hole `i`): also the free region
    /// the disc centre is in.
    pub ring: usize,
    /// Sample number along the ring (consecutive numbers are neighbours on the surface).
    pub seq: usize,
    /// Arc length of the disc-centre path from the ring's first vertex, px.
    pub s_px: f64,
    /// Angle between this normal and the nearest edge normal, rad: 0 on an edge, up to half
    /// the corner's turn on a corner (where a disc contact is fragile).
    pub corner_rad: f64,
    /// Distance from the disc centre to every edge that does not carry the contact, px: how
    /// far the disc is from catching a second feature (notches, the other side of a slot).
    pub clearance_px: f64,
    /// Distance from the contact point to the nearest end of its edge, px (0 on a corner):
    /// the disc must be a px or two from a vertex before the contact normal is well defined.
    pub vertex_px: f64,
}

/// Every feasible contact of a letter, with per-ring path lengths.
#[derive(Debug, Clone)]
pub struct ContactSet {
    /// Feasible contacts, grouped by ring, in path order.
    pub all: Vec<Contact>,
    /// Total disc-centre path length of each ring, px (periodic `s_px`).
    pub ring_length_px: Vec<f64>,
    /// Samples per ring, feasible or not (periodic `seq`).
    pub ring_samples: Vec<usize>,
}

impl ContactSet {
    /// Samples the offset outline of `polygon` for a disc of `radius_px`.
    pub fn new(polygon: &Polygon, radius_px: f64) -> ContactSet {
        let mut all = Vec::new();
        let mut lengths = Vec::new();
        let mut counts = Vec::new();
        for (r, ring) in polygon.rings.iter().enumerate() {
            let n = ring.len();
            let dir = |k: usize| {
                let d = sub(ring[(k + 1) % n], ring[k % n]);
                scale(d, 1.0 / norm(d))
            };
            let normal = |k: usize| {
                let d = dir(k);
                [d[1], -d[0]]
            };
            let mut s = 0.0;
            let mut seq = 0;
            let mut push = |q: Point,
                            nrm: Point,
                            s: f64,
                            corner: f64,
                            vertex: f64,
                            own: (usize, usize),
                            seq: &mut usize| {
                let c = add(q, scale(nrm, radius_px));
                let clearance = second_clearance(polygon, r, own, c);
                let cl = polygon.closest(c);
                let ok = cl.dist_px >= radius_px - 1e-6 && polygon.region(c) == Some(r);
                if ok {
                    all.push(Contact {
                        center: c,
                        point: q,
                        normal: nrm,
                        ring: r,
                        seq: *seq,
                        s_px: s,
                        corner_rad: corner,
                        clearance_px: clearance,
                        vertex_px: vertex,
                    });
                }
                *seq += 1;
            };
            for k in 0..n {
                // Corner at vertex k: arc from the previous edge's normal to this edge's.
                let (dp, dk) = (dir(k + n - 1), dir(k));
                let turn = cross(dp, dk).atan2(dot(dp, dk));
                if turn > 1e-9 {
                    let len = radius_px * turn;
                    let m = (len / SAMPLE_SPACING_PX).ceil().max(1.0) as usize;
                    let n0 = normal(k + n - 1);
                    for i in 0..m {
                        let a = turn * i as f64 / m as f64;
                        let corner = a.min(turn - a);
                        push(
                            ring[k],
                            rotate(n0, a),
                            s + len * i as f64 / m as f64,
                            corner,
                            0.0,
                            ((k + n - 1) % n, k),
                            &mut seq,
                        );
                    }
                    s += len;
                }
                let (a, b) = (ring[k], ring[(k + 1) % n]);
                let len = norm(sub(b, a));
                let m = (len / SAMPLE_SPACING_PX).ceil().max(1.0) as usize;
                let nk = normal(k);
                for i in 0..m {
                    let t = i as f64 / m as f64;
                    let vertex = (len * t).min(len * (1.0 - t));
                    push(
                        add(a, scale(sub(b, a), t)),
                        nk,
                        s + len * t,
                        0.0,
                        vertex,
                        (k, k),
                        &mut seq,
                    );
                }
                s += len;
            }
            lengths.push(s);
            counts.push(seq);
        }
        ContactSet {
            all,
            ring_length_px: lengths,
            ring_samples: counts,
        }
    }

    /// Contacts reachable from free region `region` (0 = outside).
    pub fn in_region(&self, region: usize) -> impl Iterator<Item = (usize, &Contact)> {
        self.all
            .iter()
            .enumerate()
            .filter(move |(_, c)| c.ring == region)
    }

    /// The contact whose disc centre is nearest to the body-frame point `p` within `region`.
    pub fn nearest(&self, p: Point, region: usize) -> Option<usize> {
        self.in_region(region)
            .map(|(i, c)| (i, sub(c.center, p)))
            .min_by(|a, b| dot(a.1, a.1).total_cmp(&dot(b.1, b.1)))
            .map(|(i, _)| i)
    }

    /// Whether contacts `a` and `b` lie on one unbroken stretch of feasible samples of the
    /// same ring (so the pusher can slide from one to the other), and the path length between
    /// them along that stretch, px.
    pub fn slide_length(&self, a: usize, b: usize) -> Option<f64> {
        let (ca, cb) = (&self.all[a], &self.all[b]);
        if ca.ring != cb.ring {
            return None;
        }
        if a == b {
            return Some(0.0);
        }
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        let unbroken = (lo..hi).all(|i| self.all[i + 1].seq == self.all[i].seq + 1);
        unbroken.then(|| (self.all[hi].s_px - self.all[lo].s_px).abs())
    }
}

/// Distance from `c` to the letter's boundary, ignoring the stretch of ring `ring` that can
/// be reached from edges `own` through convex (or straight) vertices within
/// [`OWN_STRETCH_PX`]: what the disc at `c` could catch besides its contact.
fn second_clearance(polygon: &Polygon, ring: usize, own: (usize, usize), c: Point) -> f64 {
    let rr = &polygon.rings[ring];
    let n = rr.len();
    let mut skip = vec![false; n];
    skip[own.0] = true;
    skip[own.1] = true;
    let turn_at = |v: usize| {
        let d0 = sub(rr[v], rr[(v + n - 1) % n]);
        let d1 = sub(rr[(v + 1) % n], rr[v]);
        cross(d0, d1).atan2(dot(d0, d1))
    };
    // Forward from own.1: vertex (e + 1) joins edge e to e + 1.
    let mut len = 0.0;
    let mut e = own.1;
    for _ in 0..n {
        let v = (e + 1) % n;
        if turn_at(v) < -0.05 || len > OWN_STRETCH_PX {
            break;
        }
        e = v;
        skip[e] = true;
        len += norm(sub(rr[(e + 1) % n], rr[e]));
    }
    let mut len = 0.0;
    let mut e = own.0;
    for _ in 0..n {
        let v = e;
        if turn_at(v) < -0.05 || len > OWN_STRETCH_PX {
            break;
        }
        e = (e + n - 1) % n;
        skip[e] = true;
        len += norm(sub(rr[(e + 1) % n], rr[e]));
    }
    let mut clearance = f64::INFINITY;
    for (ri, other) in polygon.rings.iter().enumerate() {
        let m = other.len();
        for k in 0..m {
            if ri == ring && skip[k] {
                continue;
            }
            let (q, _) = closest_on_segment(c, other[k], other[(k + 1) % m]);
            clearance = clearance.min(norm(sub(c, q)));
        }
    }
    clearance
}

/// Length of convex boundary next to a contact that cannot be a second contact, px.
pub const OWN_STRETCH_PX: f64 = 30.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_contacts_cover_offset_outline() {
        let sq = [[0.0, 0.0], [60.0, 0.0], [60.0, 60.0], [0.0, 60.0]];
        let p = Polygon::new(&sq, &[]);
        let cs = ContactSet::new(&p, 15.0);
        let expected = 240.0 + std::f64::consts::TAU * 15.0;
        assert!((cs.ring_length_px[0] - expected).abs() < 1e-9);
        assert!(cs.all.len() > 100);
        for c in &cs.all {
            assert!((p.closest(c.center).dist_px - 15.0).abs() < 1e-9);
        }
        // A hole narrower than the disc admits no contact.
        let hole = vec![[20.0, 20.0], [40.0, 20.0], [40.0, 40.0], [20.0, 40.0]];
        let p = Polygon::new(&sq, &[hole]);
        let cs = ContactSet::new(&p, 15.0);
        assert_eq!(cs.in_region(1).count(), 0);
    }
}
