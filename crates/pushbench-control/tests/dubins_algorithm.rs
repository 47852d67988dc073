//! Unit tests of the unchanged method: limit surface, flatness and Dubins planning.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use pushbench_control::dubins::algorithm::{
    DubinsPath, FlatPushing, FlatnessError, LimitSurface, PointContact, Stabilizer, Word,
};
use pushbench_planar::dubins::advance;
use pushbench_planar::geometry::{integrate_body_twist, wrap_angle};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

// ---- limit surface ---------------------------------------------------------------------

#[test]
fn force_through_centre_translates() {
    let ls = LimitSurface::new(40.0).unwrap();
    // A force whose line passes through the centre of mass: zero moment, pure translation.
    let t = ls.twist_of_point_force([30.0, 40.0], [-0.6, -0.8]);
    assert!(close(t[2], 0.0, 1e-12));
    assert!(close(t[0], -0.6, 1e-12) && close(t[1], -0.8, 1e-12));
    assert!(LimitSurface::center_of_rotation(t).is_none());
}

#[test]
fn twist_is_a_times_wrench() {
    let c = 25.0;
    let ls = LimitSurface::new(c).unwrap();
    for w in [[1.0, 0.0, 10.0], [0.3, -2.0, -40.0], [0.0, 0.0, 5.0]] {
        let t = ls.twist(w);
        assert_eq!(t, [w[0], w[1], w[2] / (c * c)]);
        // Normal to the level set: the gradient of wᵀAw is 2Aw.
        let h = 1e-6;
        for i in 0..3 {
            let mut wp = w;
            wp[i] += h;
            let mut wm = w;
            wm[i] -= h;
            let g = (ls.value(wp) - ls.value(wm)) / (2.0 * h);
            assert!(close(g, 2.0 * t[i], 1e-6), "gradient {i}");
        }
        let back = ls.wrench(t);
        for i in 0..3 {
            assert!(close(back[i], w[i], 1e-9));
        }
    }
}

#[test]
fn centre_of_rotation_is_the_pole_of_the_force_line() {
    // Force line at distance d from the centre: the centre of rotation lies on the other side,
    // at distance c²/d (the pole–polar relation of the ellipsoidal limit surface).
    let c = 30.0;
    let ls = LimitSurface::new(c).unwrap();
    let d = 12.0;
    let t = ls.twist_of_point_force([d, 50.0], [0.0, -1.0]);
    let r = LimitSurface::center_of_rotation(t).unwrap();
    assert!(close(r[0], -c * c / d, 1e-9), "{r:?}");
    assert!(close(r[1], 0.0, 1e-9), "{r:?}");
}

#[test]
fn radius_of_gyration_of_a_rectangle() {
    // ∫r²dA/A of a w×h rectangle about its centre is (w²+h²)/12.
    let (w, h) = (20.0, 140.0);
    let rect = [
        [-w / 2.0, -h / 2.0],
        [w / 2.0, -h / 2.0],
        [w / 2.0, h / 2.0],
        [-w / 2.0, h / 2.0],
    ];
    let ls = LimitSurface::uniform_polygon(&rect, &[], [0.0, 0.0]).unwrap();
    assert!(close(ls.c2(), (w * w + h * h) / 12.0, 1e-9));
    let m = LimitSurface::from_moment((w * w + h * h) / 12.0, 1.0).unwrap();
    assert!(close(m.c_px(), ls.c_px(), 1e-12));
}

// ---- flatness --------------------------------------------------------------------------

fn flat(point: [f64; 2], normal: [f64; 2], mu: f64) -> FlatPushing {
    FlatPushing::new(
        LimitSurface::new(35.0).unwrap(),
        PointContact {
            point_px: point,
            normal,
            mu,
        },
    )
    .unwrap()
}

#[test]
fn flat_output_moves_like_a_car() {
    let f = flat([50.0, -20.0], [-0.9, 0.45], 0.6);
    let (kmin, kmax) = f.curvature_bounds();
    assert!(kmin < 0.0 && kmax > 0.0);
    for k in [kmin, 0.5 * kmin, 0.0, 0.3 * kmax, kmax] {
        let pose = [100.0, 200.0, 0.7];
        let car0 = f.car_pose(pose);
        let ds = 1e-3;
        let t = f.object_twist_per_px(k);
        let next = integrate_body_twist(pose, [t[0] * ds, t[1] * ds, t[2] * ds]);
        let car1 = f.car_pose(next);
        let (dx, dy) = (car1[0] - car0[0], car1[1] - car0[1]);
        let travel = dx.hypot(dy);
        assert!(close(travel, ds, 1e-9), "unit speed: {travel}");
        // Velocity along the heading (no sideways slip of the flat output).
        let along = dx * car0[2].cos() + dy * car0[2].sin();
        assert!(close(along, ds, 1e-9), "along {along}");
        assert!(
            close(wrap_angle(car1[2] - car0[2]) / ds, k, 1e-9),
            "curvature"
        );
        // The force stays in the cone.
        assert!(f.sticks(f.force_angle_for_curvature(k) * (1.0 - 1e-9)));
    }
}

#[test]
fn curvature_bound_is_set_by_the_cone() {
    // Contact on the axis, normal through the centre: r_min = c² / (ℓ μ).
    let (c, l, mu) = (35.0, 60.0, 0.5);
    let f = FlatPushing::new(
        LimitSurface::new(c).unwrap(),
        PointContact {
            point_px: [l, 0.0],
            normal: [-1.0, 0.0],
            mu,
        },
    )
    .unwrap();
    assert!(close(f.min_turning_radius_px(), c * c / (l * mu), 1e-9));
    let q = f.flat_output_body_px();
    assert!(close(q[0], -c * c / l, 1e-12) && close(q[1], 0.0, 1e-12));
    assert!(close(f.heading_offset_rad().abs(), PI, 1e-12));
    // Pose round trip.
    let pose = [10.0, -5.0, 2.0];
    let back = f.object_pose(f.car_pose(pose));
    for i in 0..3 {
        assert!(close(back[i], pose[i], 1e-9));
    }
}

#[test]
fn one_sided_cone_is_rejected() {
    let ls = LimitSurface::new(35.0).unwrap();
    // Normal far from the direction to the centre, small μ: cannot push straight.
    let r = FlatPushing::new(
        ls,
        PointContact {
            point_px: [50.0, 0.0],
            normal: [0.0, 1.0],
            mu: 0.3,
        },
    );
    assert_eq!(r.unwrap_err(), FlatnessError::OneSided);
    let r = FlatPushing::new(
        ls,
        PointContact {
            point_px: [0.0, 0.0],
            normal: [1.0, 0.0],
            mu: 0.3,
        },
    );
    assert_eq!(r.unwrap_err(), FlatnessError::Degenerate);
}

#[test]
fn sticking_pusher_velocity_matches_contact_point() {
    let f = flat([40.0, 30.0], [-0.8, -0.6], 0.7);
    let k = 0.5 * f.curvature_bounds().1;
    let v = f.pusher_velocity_per_px(k);
    let pose = [0.0, 0.0, 0.0];
    let t = f.object_twist_per_px(k);
    let ds = 1e-4;
    let next = integrate_body_twist(pose, [t[0] * ds, t[1] * ds, t[2] * ds]);
    let p = f.contact().point_px;
    let pw = pushbench_planar::geometry::to_world(next, p);
    assert!(close((pw[0] - p[0]) / ds, v[0], 1e-3) && close((pw[1] - p[1]) / ds, v[1], 1e-3));
    let cmd = f.contact_frame_command(k);
    assert!(cmd[0] > 0.0, "the pusher moves into the object");
}

// ---- Dubins planner --------------------------------------------------------------------

#[test]
fn straight_line() {
    let p = DubinsPath::shortest([0.0, 0.0, 0.0], [100.0, 0.0, 0.0], 10.0).unwrap();
    assert!(close(p.length_px(), 100.0, 1e-9));
    assert!(matches!(
        p.word(),
        Word::Lsl | Word::Rsr | Word::Lsr | Word::Rsl
    ));
    assert!(p.segment_lengths_px()[0] < 1e-9 && p.segment_lengths_px()[2] < 1e-9);
}

#[test]
fn half_turn_u_turn() {
    // Goal 2r to the left, facing back: a single left half circle, length π r.
    let r = 10.0;
    let p = DubinsPath::shortest([0.0, 0.0, 0.0], [0.0, 2.0 * r, PI], r).unwrap();
    assert!(close(p.length_px(), PI * r, 1e-9), "{}", p.length_px());
}

#[test]
fn u_turn_closer_than_two_radii_is_lrl_or_rlr() {
    // Reversing heading with the goal only r to the side needs a CCC path.
    let r = 10.0;
    let p = DubinsPath::shortest([0.0, 0.0, 0.0], [0.0, r, PI], r).unwrap();
    assert!(matches!(p.word(), Word::Lrl | Word::Rlr), "{:?}", p.word());
    // Known length: RLR with the middle arc of 2π − 2·acos(1/4)... check against brute force.
    let brute = brute_force_length([0.0, 0.0, 0.0], [0.0, r, PI], r);
    assert!(
        p.length_px() <= brute + 0.05 * r,
        "{} vs brute {}",
        p.length_px(),
        brute
    );
}

#[test]
fn classic_cases_match_closed_forms() {
    let r = 1.0;
    // Same heading, goal behind: a full loop isn't needed; known LSL/RSR length for (0,0,0) to (−4,0,0)?
    // Turning in place to the same position: the shortest path is a full circle (2πr).
    let loop_path = DubinsPath::shortest([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], r).unwrap();
    assert!(loop_path.length_px() < 1e-9); // already there
    // Quarter turn: goal at (r, r) heading π/2 is a single left quarter arc.
    let q = DubinsPath::shortest([0.0, 0.0, 0.0], [r, r, FRAC_PI_2], r).unwrap();
    assert!(close(q.length_px(), FRAC_PI_2 * r, 1e-9));
    assert_eq!(
        q.word().segments()[0],
        pushbench_control::dubins::algorithm::Segment::Left
    );
    // LSL with a straight piece: goal (3, 2) heading π/2 → quarter arc to (1,1)? no: arc then straight up.
    let p = DubinsPath::shortest([0.0, 0.0, 0.0], [1.0, 3.0, FRAC_PI_2], r).unwrap();
    assert!(
        close(p.length_px(), FRAC_PI_2 + 2.0, 1e-9),
        "{}",
        p.length_px()
    );
    // Every word reaches the goal it was solved for.
    for goal in [
        [5.0, 1.0, 2.0],
        [-3.0, 2.0, -1.0],
        [0.5, -0.5, 3.0],
        [10.0, -7.0, 0.1],
    ] {
        for path in DubinsPath::all([0.0, 0.0, 0.3], goal, r) {
            let e = path.end();
            assert!(close(e[0], goal[0], 1e-6) && close(e[1], goal[1], 1e-6));
            assert!(close(wrap_angle(e[2] - goal[2]), 0.0, 1e-6));
        }
    }
}

#[test]
fn shortest_beats_brute_force_sampling() {
    let r = 20.0;
    let cases = [
        ([0.0, 0.0, 0.0], [60.0, 30.0, 2.5]),
        ([10.0, 5.0, 1.0], [-40.0, 20.0, -2.0]),
        ([0.0, 0.0, 0.0], [5.0, 3.0, PI]),
        ([0.0, 0.0, 0.0], [-30.0, 0.0, 0.0]),
    ];
    for (a, b) in cases {
        let p = DubinsPath::shortest(a, b, r).unwrap();
        let brute = brute_force_length(a, b, r);
        // The scan lands within 0.02 r of the goal, so it may undercut by about that much.
        assert!(
            p.length_px() <= brute + 0.05 * r,
            "{} > {brute}",
            p.length_px()
        );
    }
}

#[test]
fn paths_are_continuous_and_curvature_bounded() {
    let r = 15.0;
    for goal in [
        [40.0, 10.0, 1.0],
        [-20.0, 25.0, -2.5],
        [3.0, 1.0, PI],
        [0.0, 50.0, 0.2],
    ] {
        for path in DubinsPath::all([0.0, 0.0, 0.0], goal, r) {
            let samples = path.sample_many(0.25);
            for w in samples.windows(2) {
                let (s0, p0) = w[0];
                let (s1, p1) = w[1];
                let ds = s1 - s0;
                let step = (p1[0] - p0[0]).hypot(p1[1] - p0[1]);
                assert!(step <= ds + 1e-9, "position jump");
                let turn = wrap_angle(p1[2] - p0[2]).abs();
                assert!(turn <= ds / r + 1e-9, "curvature above 1/r");
                // Heading is the direction of motion.
                if step > 1e-6 {
                    let dir = (p1[1] - p0[1]).atan2(p1[0] - p0[0]);
                    let mid = p0[2] + 0.5 * wrap_angle(p1[2] - p0[2]);
                    // A chord's direction is the mid-heading on one segment; across a
                    // segment boundary it can differ by at most ds/(2r).
                    assert!(
                        wrap_angle(dir - mid).abs() <= 0.5 * ds / r + 1e-9,
                        "heading discontinuity"
                    );
                }
            }
            for (s, _) in &samples {
                assert!(path.curvature_at(*s).abs() <= 1.0 / r + 1e-12);
            }
        }
    }
}

#[test]
fn asymmetric_radii_reach_the_goal_and_respect_each_bound() {
    let (rl, rr) = (12.0, 40.0);
    for goal in [
        [60.0, 30.0, 2.5],
        [-40.0, 20.0, -2.0],
        [5.0, 3.0, PI],
        [-30.0, 0.0, 0.0],
    ] {
        let all = DubinsPath::all_lr([0.0, 0.0, 0.0], goal, rl, rr);
        assert!(!all.is_empty());
        for path in &all {
            let e = path.end();
            assert!(close(e[0], goal[0], 1e-6) && close(e[1], goal[1], 1e-6));
            for (s, _) in path.sample_many(0.5) {
                let k = path.curvature_at(s);
                assert!(k <= 1.0 / rl + 1e-12 && k >= -1.0 / rr - 1e-12);
            }
        }
        let best = DubinsPath::shortest_lr([0.0, 0.0, 0.0], goal, rl, rr).unwrap();
        let brute = brute_force_length_lr([0.0, 0.0, 0.0], goal, rl, rr);
        assert!(
            best.length_px() <= brute + 0.05 * rl.max(rr),
            "{} > {brute}",
            best.length_px()
        );
    }
    // Equal radii give the classic paths.
    let a = DubinsPath::shortest_lr([0.0, 0.0, 0.0], [10.0, 5.0, 1.0], 7.0, 7.0).unwrap();
    let b = DubinsPath::shortest([0.0, 0.0, 0.0], [10.0, 5.0, 1.0], 7.0).unwrap();
    assert!(close(a.length_px(), b.length_px(), 1e-12));
}

/// Shortest length found by scanning the first two segments of every word on a grid and
/// closing with the last arc when it lands on the goal: an upper bound the planner must meet.
fn brute_force_length(a: [f64; 3], b: [f64; 3], r: f64) -> f64 {
    brute_force_length_lr(a, b, r, r)
}

fn brute_force_length_lr(a: [f64; 3], b: [f64; 3], rl: f64, rr: f64) -> f64 {
    use pushbench_control::dubins::algorithm::Segment;
    let rad = |s: Segment| if s == Segment::Left { rl } else { rr };
    let mut best = f64::INFINITY;
    let n = 180;
    for word in Word::ALL {
        let segs = word.segments();
        for i in 0..n {
            let t = TAU * i as f64 / n as f64 * rad(segs[0]);
            let p1 = advance(a, segs[0].curvature_lr(rl, rr), t);
            for j in 0..n {
                let mid = if segs[1] == Segment::Straight {
                    j as f64 * 2.0
                } else {
                    TAU * j as f64 / n as f64 * rad(segs[1])
                };
                let p2 = advance(p1, segs[1].curvature_lr(rl, rr), mid);
                let turn = if segs[2] == Segment::Left {
                    b[2] - p2[2]
                } else {
                    p2[2] - b[2]
                };
                let q = wrap_angle(turn).rem_euclid(TAU) * rad(segs[2]);
                let p3 = advance(p2, segs[2].curvature_lr(rl, rr), q);
                if (p3[0] - b[0]).hypot(p3[1] - b[1]) < 0.02 * rl.min(rr) {
                    best = best.min(t + mid + q);
                }
            }
        }
    }
    best
}

// ---- stabilisation ---------------------------------------------------------------------

#[test]
fn stabilizer_converges_onto_a_straight_path() {
    let path = DubinsPath::shortest([0.0, 0.0, 0.0], [400.0, 0.0, 0.0], 30.0).unwrap();
    let stab = Stabilizer { length_px: 25.0 };
    let mut car = [0.0, 8.0, 0.2];
    let mut s = 0.0;
    for _ in 0..300 {
        let e = stab.error(&path, car, s - 2.0, s + 10.0);
        s = e.s_px;
        let k = stab.curvature(&e, -1.0 / 30.0, 1.0 / 30.0);
        car = advance(car, k, 1.0);
    }
    assert!(car[1].abs() < 0.05 && car[2].abs() < 0.01, "{car:?}");
}
