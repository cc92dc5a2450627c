//! The trajectory functions of the C ABI, called as C calls them (raw pointers, structs
//! the caller owns), against the Rust API; and their errors.

use proptest::prelude::*;
use sslplan::*;
use sslplan_trajectory::{Composed2d, DVec2, Limits, Traj1d, Traj2d, TrajOrientation};
use std::mem::MaybeUninit;

fn v(x: f64, y: f64) -> sslplan_vec2 {
    sslplan_vec2 { x, y }
}

fn lim(vmax: f64, amax: f64) -> sslplan_limits {
    sslplan_limits { vmax, amax }
}

/// The last error message of this thread, through `sslplan_last_error`.
fn last_error() -> String {
    let mut buf = [0u8; 600];
    let n = unsafe { sslplan_last_error(buf.as_mut_ptr().cast(), buf.len()) };
    let end = buf.iter().position(|&b| b == 0).unwrap();
    assert_eq!(end, n.min(buf.len() - 1));
    String::from_utf8(buf[..end].to_vec()).unwrap()
}

fn new2d(s0: DVec2, v0: DVec2, s1: DVec2, l: Limits) -> (sslplan_status, sslplan_traj2d) {
    let mut t = MaybeUninit::<sslplan_traj2d>::zeroed();
    let st =
        unsafe { sslplan_traj2d_new(s0.into(), v0.into(), s1.into(), l.into(), t.as_mut_ptr()) };
    (st, unsafe { t.assume_init() })
}

fn sample2d(t: &sslplan_traj2d, time: f64) -> sslplan_state2d {
    let mut s = sslplan_state2d::default();
    assert_eq!(
        unsafe { sslplan_traj2d_sample(t, time, &mut s) },
        SSLPLAN_OK
    );
    s
}

fn field_point() -> impl Strategy<Value = DVec2> {
    (-6.0..6.0f64, -4.5..4.5f64).prop_map(|(x, y)| DVec2::new(x, y))
}

fn limits() -> impl Strategy<Value = Limits> {
    (0.5..5.0f64, 0.5..6.0f64).prop_map(|(v, a)| Limits::new(v, a).unwrap())
}

fn same2d(c: sslplan_state2d, r: sslplan_trajectory::State2d) -> bool {
    c.pos == r.pos.into() && c.vel == r.vel.into() && c.acc == r.acc.into()
}

proptest! {
    #[test]
    fn traj2d_through_the_abi_is_the_rust_trajectory(
        s0 in field_point(), v0 in field_point(), s1 in field_point(), l in limits(),
        frac in -0.5..1.5f64,
    ) {
        let v0 = v0 / 2.0;
        let rust = Traj2d::new(s0, v0, s1, l).unwrap();
        let (st, c) = new2d(s0, v0, s1, l);
        prop_assert_eq!(st, SSLPLAN_OK);
        let mut total = f64::NAN;
        prop_assert_eq!(unsafe { sslplan_traj2d_total_time(&c, &mut total) }, SSLPLAN_OK);
        prop_assert_eq!(total, rust.total_time());
        let t = frac * total;
        prop_assert!(same2d(sample2d(&c, t), rust.state(t)));
        // A copy (memcpy) of the struct is the same trajectory.
        let copy: sslplan_traj2d = unsafe { std::ptr::read(&c) };
        prop_assert!(same2d(sample2d(&copy, t), rust.state(t)));
    }

    #[test]
    fn traj1d_and_orientation_through_the_abi_are_the_rust_ones(
        s0 in -10.0..10.0f64, v0 in -4.0..4.0f64, s1 in -10.0..10.0f64, l in limits(),
        frac in -0.5..1.5f64,
    ) {
        let rust = Traj1d::new(s0, v0, s1, l).unwrap();
        let mut c = MaybeUninit::<sslplan_traj1d>::uninit();
        prop_assert_eq!(unsafe { sslplan_traj1d_new(s0, v0, s1, l.into(), c.as_mut_ptr()) }, SSLPLAN_OK);
        let t = frac * rust.total_time();
        let mut s = sslplan_state1d::default();
        prop_assert_eq!(unsafe { sslplan_traj1d_sample(c.as_ptr(), t, &mut s) }, SSLPLAN_OK);
        let r = rust.state(t);
        prop_assert_eq!((s.pos, s.vel, s.acc), (r.pos, r.vel, r.acc));

        let rust = TrajOrientation::new(s0, v0, s1, l).unwrap();
        let mut c = MaybeUninit::<sslplan_traj_orientation>::uninit();
        prop_assert_eq!(unsafe { sslplan_traj_orientation_new(s0, v0, s1, l.into(), c.as_mut_ptr()) }, SSLPLAN_OK);
        let mut total = 0.0;
        prop_assert_eq!(unsafe { sslplan_traj_orientation_total_time(c.as_ptr(), &mut total) }, SSLPLAN_OK);
        prop_assert_eq!(total, rust.total_time());
        prop_assert_eq!(unsafe { sslplan_traj_orientation_sample(c.as_ptr(), frac * total, &mut s) }, SSLPLAN_OK);
        let r = rust.state(frac * total);
        prop_assert_eq!((s.pos, s.vel, s.acc), (r.pos, r.vel, r.acc));
    }

    #[test]
    fn composed_through_the_abi_is_the_rust_composition(
        s0 in field_point(), s1 in field_point(), dest in field_point(), l in limits(),
        switch in -0.2..1.2f64, frac in -0.2..1.2f64,
    ) {
        let first = Traj2d::new(s0, DVec2::ZERO, s1, l).unwrap();
        let rust = Composed2d::new(first, switch * first.total_time(), dest, l).unwrap();
        let (_, c_first) = new2d(s0, DVec2::ZERO, s1, l);
        let mut c = MaybeUninit::<sslplan_composed2d>::uninit();
        let st = unsafe {
            sslplan_composed2d_new(&c_first, switch * first.total_time(), dest.into(), l.into(), c.as_mut_ptr())
        };
        prop_assert_eq!(st, SSLPLAN_OK);
        let (mut total, mut t_switch) = (0.0, 0.0);
        unsafe {
            prop_assert_eq!(sslplan_composed2d_total_time(c.as_ptr(), &mut total), SSLPLAN_OK);
            prop_assert_eq!(sslplan_composed2d_switch_time(c.as_ptr(), &mut t_switch), SSLPLAN_OK);
        }
        prop_assert_eq!((total, t_switch), (rust.total_time(), rust.t_switch()));
        let mut s = sslplan_state2d::default();
        let t = frac * total;
        prop_assert_eq!(unsafe { sslplan_composed2d_sample(c.as_ptr(), t, &mut s) }, SSLPLAN_OK);
        prop_assert!(same2d(s, rust.state(t)));
    }
}

#[test]
fn bad_numbers_are_invalid_arguments_with_the_name_in_the_message() {
    let ok = lim(3.0, 3.0);
    let mut t = MaybeUninit::<sslplan_traj2d>::uninit();
    let cases = [
        (v(f64::NAN, 0.0), v(0.0, 0.0), ok, "s0.x"),
        (v(0.0, 0.0), v(0.0, f64::INFINITY), ok, "v0.y"),
        (v(2e6, 0.0), v(0.0, 0.0), ok, "s0.x"),
        (v(0.0, 0.0), v(0.0, 0.0), lim(-3.0, 3.0), "vmax"),
        (v(0.0, 0.0), v(0.0, 0.0), lim(3.0, f64::NAN), "amax"),
        (v(0.0, 0.0), v(0.0, 0.0), lim(3.0, 0.0), "amax"),
    ];
    for (s0, v0, l, name) in cases {
        let st = unsafe { sslplan_traj2d_new(s0, v0, v(1.0, 1.0), l, t.as_mut_ptr()) };
        assert_eq!(st, SSLPLAN_ERROR_INVALID_ARGUMENT, "{name}");
        let msg = last_error();
        assert!(msg.starts_with("sslplan_traj2d_new: "), "{msg}");
        assert!(msg.contains(name), "{msg} should name {name}");
    }
    let st = unsafe { sslplan_traj1d_new(0.0, f64::NAN, 1.0, ok, std::ptr::null_mut()) };
    // The first problem found is reported: the value before the output pointer.
    assert_eq!(st, SSLPLAN_ERROR_INVALID_ARGUMENT);
    let st = unsafe { sslplan_traj_orientation_new(f64::NAN, 0.0, 1.0, ok, std::ptr::null_mut()) };
    assert_eq!(st, SSLPLAN_ERROR_INVALID_ARGUMENT);
}

#[test]
fn null_pointers_and_unfilled_structs_are_errors() {
    let l = lim(3.0, 3.0);
    unsafe {
        let st = sslplan_traj2d_new(
            v(0.0, 0.0),
            v(0.0, 0.0),
            v(1.0, 0.0),
            l,
            std::ptr::null_mut(),
        );
        assert_eq!(st, SSLPLAN_ERROR_NULL_POINTER);
        assert_eq!(last_error(), "sslplan_traj2d_new: out is a null pointer");
        let mut s = sslplan_state2d::default();
        assert_eq!(
            sslplan_traj2d_sample(std::ptr::null(), 0.0, &mut s),
            SSLPLAN_ERROR_NULL_POINTER
        );
        assert!(last_error().contains("traj is a null pointer"));
        let (_, t) = new2d(
            DVec2::ZERO,
            DVec2::ZERO,
            DVec2::X,
            Limits::new(3.0, 3.0).unwrap(),
        );
        assert_eq!(
            sslplan_traj2d_sample(&t, 0.0, std::ptr::null_mut()),
            SSLPLAN_ERROR_NULL_POINTER
        );
        assert_eq!(
            sslplan_traj2d_total_time(&t, std::ptr::null_mut()),
            SSLPLAN_ERROR_NULL_POINTER
        );
        assert_eq!(
            sslplan_traj2d_sample(&t, f64::NAN, &mut s),
            SSLPLAN_ERROR_INVALID_ARGUMENT
        );
        assert!(last_error().contains("NaN"));
        // Infinite times are the ends.
        assert_eq!(sslplan_traj2d_sample(&t, f64::INFINITY, &mut s), SSLPLAN_OK);
        assert_eq!(s.pos, v(1.0, 0.0));

        let zeroed = MaybeUninit::<sslplan_traj2d>::zeroed();
        let mut total = 0.0;
        assert_eq!(
            sslplan_traj2d_total_time(zeroed.as_ptr(), &mut total),
            SSLPLAN_ERROR_INVALID_ARGUMENT
        );
        assert!(last_error().contains("was not filled by sslplan_traj2d_new"));
        let zeroed = MaybeUninit::<sslplan_composed2d>::zeroed();
        assert_eq!(
            sslplan_composed2d_sample(zeroed.as_ptr(), 0.0, &mut s),
            SSLPLAN_ERROR_INVALID_ARGUMENT
        );
    }
}

#[test]
fn last_error_cuts_to_the_buffer_and_reports_the_full_length() {
    let st = unsafe {
        sslplan_traj2d_new(
            v(0.0, 0.0),
            v(0.0, 0.0),
            v(1.0, 0.0),
            lim(3.0, 3.0),
            std::ptr::null_mut(),
        )
    };
    assert_eq!(st, SSLPLAN_ERROR_NULL_POINTER);
    let full = "sslplan_traj2d_new: out is a null pointer";
    let n = unsafe { sslplan_last_error(std::ptr::null_mut(), 0) };
    assert_eq!(n, full.len());
    let mut small = [0x55u8; 8];
    let n = unsafe { sslplan_last_error(small.as_mut_ptr().cast(), small.len()) };
    assert_eq!(n, full.len());
    assert_eq!(&small[..7], &full.as_bytes()[..7]);
    assert_eq!(small[7], 0);
    // Another thread has its own (empty) last error.
    let other = std::thread::spawn(|| unsafe { sslplan_last_error(std::ptr::null_mut(), 0) });
    assert_eq!(other.join().unwrap(), 0);
}

#[test]
fn status_names_and_abi_version() {
    let name = |s: i32| {
        unsafe { std::ffi::CStr::from_ptr(sslplan_status_name(s)) }
            .to_str()
            .unwrap()
    };
    assert_eq!(name(SSLPLAN_OK as i32), "SSLPLAN_OK");
    assert_eq!(name(SSLPLAN_ERROR_SIZE as i32), "SSLPLAN_ERROR_SIZE");
    assert_eq!(
        name(SSLPLAN_ERROR_INTERNAL as i32),
        "SSLPLAN_ERROR_INTERNAL"
    );
    assert_eq!(name(99), "unknown status");
    assert_eq!(sslplan_abi_version(), SSLPLAN_ABI_VERSION);
}
