use sslplan_trajectory::*;
#[test]
fn smoke() {
    let l = Limits::new(3.0, 3.0).unwrap();
    for (s0, v0, s1) in [
        (0.0, 0.0, 1.0),
        (0.0, 2.5, 0.1),
        (0.0, -2.0, 3.0),
        (0.0, 4.0, 5.0),
        (1.0, 0.0, -5.0),
    ] {
        let t = Traj1d::new(s0, v0, s1, l).unwrap();
        let e = t.state(t.total_time() - 1e-12);
        assert!(
            (e.pos - s1).abs() < 1e-6 && e.vel.abs() < 1e-6,
            "{s0} {v0} {s1} {:?} {:?}",
            e,
            t
        );
    }
    let t = Traj2d::new(DVec2::ZERO, DVec2::new(1.0, -1.0), DVec2::new(3.0, 2.0), l).unwrap();
    assert!((t.x().total_time() - t.y().total_time()).abs() < 1e-6);
}
