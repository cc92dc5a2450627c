//! The first guess of the split (the module docs of the search, "First guess").

use super::*;

/// The first guess: `tan alpha = a_y / a_x` with `a = d / vmax - u / amax`, the
/// synchronization of `T ~ a / k`, which is the time of a long trapezoid (the `u^2 / k^2`
/// term neglected) and exact for rest to rest, refined by Newton steps on the model with
/// that term; else from the distances including braking.
#[inline]
pub(crate) fn first_guess(x: &Axis, y: &Axis, l: &InvLimits) -> f64 {
    let (ax, ay) = (
        x.d * l.inv_vmax - x.u * l.inv_amax,
        y.d * l.inv_vmax - y.u * l.inv_amax,
    );
    if ax > 0.0 && ay > 0.0 {
        // Newton steps on the long-trapezoid model including its u^2 terms,
        // T ~ vmax/amax + a/k + b/k^2 with b = u^2 / (2 amax vmax): with r = sqrt(1 + t^2)
        // (1/cos = r, 1/sin = r/t) the synchronization a_x/cos + b_x/cos^2 = a_y/sin +
        // b_y/sin^2 is h(t) = a_x t^2 + r (b_x t^2 - b_y) - a_y t = 0.
        let b = 0.5 * l.inv_amax * l.inv_vmax;
        let (bx, by) = (b * x.u * x.u, b * y.u * y.u);
        let mut t = ay / ax;
        for _ in 0..GUESS_ITERATIONS {
            let next = guess_newton_step(t, (ax, ay), (bx, by));
            // The model root is positive; a wild step keeps the previous value.
            if next > 0.0 {
                t = next;
            }
        }
        t
    } else {
        let half = 0.5 * l.inv_amax;
        (y.d + y.u * y.u * half) / (x.d + x.u * x.u * half)
    }
    .clamp(TAN_MIN, TAN_MAX)
}

/// One Newton step of the first guess's model from `t = tan alpha`: the root of
/// `h(t) = a_x t^2 + r (b_x t^2 - b_y) - a_y t` with `r = sqrt(1 + t^2)` ([`first_guess`]).
#[inline(always)]
fn guess_newton_step(t: f64, (ax, ay): (f64, f64), (bx, by): (f64, f64)) -> f64 {
    let t2 = 1.0 + t * t;
    let r = crate::sqrt(t2);
    // 1 / r as r / (1 + t^2): the division does not wait for the square root.
    let inv_r = r * (1.0 / t2);
    let w = bx * t * t - by;
    let h = ax * t * t + r * w - ay * t;
    let dh = 2.0 * ax * t + t * inv_r * w + 2.0 * r * bx * t - ay;
    t - h / dh
}

/// [`first_guess`] without branches, the same bits: both cases computed (their one
/// division shared), one selected. For the batched search.
#[inline(always)]
pub(crate) fn first_guess_selected(x: &Axis, y: &Axis, l: &InvLimits) -> f64 {
    let (ax, ay) = (
        x.d * l.inv_vmax - x.u * l.inv_amax,
        y.d * l.inv_vmax - y.u * l.inv_amax,
    );
    let model = (ax > 0.0) & (ay > 0.0);
    let half = 0.5 * l.inv_amax;
    let num = crate::select(model, ay, y.d + y.u * y.u * half);
    let den = crate::select(model, ax, x.d + x.u * x.u * half);
    let q = num / den;
    let b = 0.5 * l.inv_amax * l.inv_vmax;
    let (bx, by) = (b * x.u * x.u, b * y.u * y.u);
    let mut t = q;
    for _ in 0..GUESS_ITERATIONS {
        let next = guess_newton_step(t, (ax, ay), (bx, by));
        t = crate::select(next > 0.0, next, t);
    }
    crate::select(model, t, q).clamp(TAN_MIN, TAN_MAX)
}
