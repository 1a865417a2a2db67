//! Brent's root finder as R's `uniroot` runs it (the C routine `R_zeroin2`),
//! for the asymptotic confidence limits and Hodges–Lehmann estimates of the
//! Wilcoxon tests, whose R values are roots of a step function found to
//! `uniroot`'s tolerance: reproducing them needs the same iterates.
//!
//! Each step takes the inverse-quadratic (or secant) interpolation step when it
//! falls inside the bracket and shrinks it fast enough, a bisection step
//! otherwise, and never a step shorter than tol_act = 2 ε |b| + tol/2; it
//! stops when the bracket half-width is within tol_act or f(b) = 0.
//!
//! Reference: R. P. Brent (1973), *Algorithms for Minimization without
//! Derivatives*, ch. 4; R `src/library/stats/src/zeroin.c`.

/// A root of `f` in [ax, bx] given f(ax) = fa and f(bx) = fb of opposite signs
/// (or one of them zero), to tolerance `tol`, in at most `max_iter` steps;
/// returns the last iterate when the budget runs out, as `uniroot` does (with a
/// warning there).
pub fn zeroin(mut f: impl FnMut(f64) -> f64, ax: f64, bx: f64, fa: f64, fb: f64, tol: f64, max_iter: usize) -> f64 {
    let (mut a, mut b) = (ax, bx);
    let (mut fa, mut fb) = (fa, fb);
    let (mut c, mut fc) = (a, fa);
    if fa == 0.0 {
        return a;
    }
    if fb == 0.0 {
        return b;
    }
    for _ in 0..=max_iter {
        let prev_step = b - a;
        if fc.abs() < fb.abs() {
            // b becomes the best approximation
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol_act = 2.0 * f64::EPSILON * b.abs() + tol / 2.0;
        let mut new_step = (c - b) / 2.0;
        if new_step.abs() <= tol_act || fb == 0.0 {
            return b;
        }
        if prev_step.abs() >= tol_act && fa.abs() > fb.abs() {
            let cb = c - b;
            let (mut p, mut q);
            if a == c {
                // secant
                let t1 = fb / fa;
                p = cb * t1;
                q = 1.0 - t1;
            } else {
                // inverse quadratic interpolation
                let qq = fa / fc;
                let t1 = fb / fc;
                let t2 = fb / fa;
                p = t2 * (cb * qq * (qq - t1) - (b - a) * (t1 - 1.0));
                q = (qq - 1.0) * (t1 - 1.0) * (t2 - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if p < 0.75 * cb * q - (tol_act * q).abs() / 2.0 && p < (prev_step * q / 2.0).abs() {
                new_step = p / q;
            }
        }
        if new_step.abs() < tol_act {
            new_step = if new_step > 0.0 { tol_act } else { -tol_act };
        }
        a = b;
        fa = fb;
        b += new_step;
        fb = f(b);
        if (fb > 0.0 && fc > 0.0) || (fb < 0.0 && fc < 0.0) {
            c = a;
            fc = fa;
        }
    }
    b
}

/// `uniroot`'s tolerance in `wilcox.test` (its argument `tol.root`).
pub const WILCOX_TOL: f64 = 1e-4;
/// `uniroot`'s default iteration budget.
pub const MAX_ITER: usize = 1000;

/// R's `uniroot(f, lower = a, upper = b, tol = 1e-4)` as `wilcox.test` calls
/// it for the Hodges–Lehmann estimates: f at both ends, then [`zeroin`];
/// `None` where R stops with an error (no sign change, or a NaN at an end).
pub fn uniroot_wilcox(mut f: impl FnMut(f64) -> f64, a: f64, b: f64) -> Option<f64> {
    let (fa, fb) = (f(a), f(b));
    if fa.is_nan() || fb.is_nan() || fa * fb > 0.0 {
        return None;
    }
    Some(zeroin(f, a, b, fa, fb, WILCOX_TOL, MAX_ITER))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_roots() {
        // R: uniroot(function(x) x^2 - 2, c(0, 2), tol = 1e-12)$root
        let r = zeroin(|x| x * x - 2.0, 0.0, 2.0, -2.0, 2.0, 1e-12, 1000);
        assert!((r - 2f64.sqrt()).abs() < 1e-11);
        assert_eq!(zeroin(|x| x, 0.0, 1.0, 0.0, 1.0, 1e-4, 1000), 0.0);
        // a step function: any point of the jump within tol
        let r = zeroin(|x| if x < 0.3 { -1.0 } else { 1.0 }, 0.0, 1.0, -1.0, 1.0, 1e-4, 1000);
        assert!((r - 0.3).abs() < 1e-4);
        assert!(uniroot_wilcox(|x| x + 2.0, 0.0, 1.0).is_none());
        assert!((uniroot_wilcox(|x| x - 0.5, 0.0, 1.0).unwrap() - 0.5).abs() < 1e-4);
    }
}
