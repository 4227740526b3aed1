//! The similarity solutions of a viscous gravity current on a horizontal plane, computed here
//! (Huppert 1982, J. Fluid Mech. 121:43, section 3), for the references the tests hold the
//! flows to.
//!
//! The lubrication equation `h_t = K (1/r) (r h^3 h_r)_r`, `K = g / (3 nu)`, with a volume
//! `Q t^alpha` (alpha = 0: a fixed volume; alpha = 1: a constant flux Q from a point source),
//! has a similarity solution, written in units where `K = Q = 1` as `h = t^beta phi(eta)`, `eta = r t^-gamma`, `gamma = (3 alpha + 1) / 8`,
//! `beta = (alpha - 1) / 4`, where
//!
//! `beta phi - gamma eta phi' = (1/eta) (eta phi^3 phi')'`, `2 pi int_0^eta_N phi eta deta = 1`,
//!
//! and at the front `phi -> 0` moving with it: `-phi^2 phi' = gamma eta_N`, so
//! `phi^3 ~ 3 gamma eta_N (eta_N - eta)`. With dimensions the front is at
//! `r_N = eta_N (K Q^3)^(1/8) t^gamma`.
//!
//! The equation is invariant under `phi -> a phi`, `eta -> a^(3/2) eta`: solved once with
//! `eta_N = 1` (integrated from the front inwards with `F = eta phi^3 phi'`,
//! `F' = eta (beta phi - gamma eta phi')`, by fourth-order Runge-Kutta in `s = (1 - eta)^(1/3)`,
//! which takes the front's root out), its volume `V_1` gives `a = V_1^(-1/4)` and
//! `eta_N = V_1^(-3/8)`.

/// The solution's constants: `eta_N` and the ratio of the volume's second moment to the
/// volume over `r_N^2` (`int phi eta^3 / int phi eta`, with `eta_N = 1`), which gives `r_N`
/// from a measured second moment.
#[derive(Debug, Clone, Copy)]
pub struct Similarity {
    pub front: f64,
    pub moment_ratio: f64,
}

/// Solves the similarity equation for a volume growing as `t^alpha`.
pub fn similarity(alpha: f64) -> Similarity {
    let gamma = (3.0 * alpha + 1.0) / 8.0;
    let beta = (alpha - 1.0) / 4.0;
    // State (phi, F) as functions of s = (1 - eta)^(1/3), from s = 0 (the front) to s = 1
    // (the origin): d eta / ds = -3 s^2.
    let rhs = |s: f64, y: [f64; 2]| -> [f64; 2] {
        let eta = 1.0 - s * s * s;
        let (phi, f) = (y[0], y[1]);
        let dphi_deta = f / (eta * phi.powi(3));
        let df_deta = eta * (beta * phi - gamma * eta * dphi_deta);
        let deta = -3.0 * s * s;
        [dphi_deta * deta, df_deta * deta]
    };
    // Near the front: phi = (3 gamma (1 - eta))^(1/3) = (3 gamma)^(1/3) s, F = -gamma eta phi.
    let s0 = 1e-4;
    let phi0 = (3.0 * gamma).cbrt() * s0;
    let mut y = [phi0, -gamma * (1.0 - s0.powi(3)) * phi0];
    let n = 400_000;
    let end = 1.0 - 1e-9;
    let ds = (end - s0) / n as f64;
    let (mut v0, mut v2) = (0.0, 0.0);
    let mut s = s0;
    for _ in 0..n {
        // Volume and second moment by the midpoint rule on the same steps.
        let k1 = rhs(s, y);
        let k2 = rhs(s + 0.5 * ds, add(y, k1, 0.5 * ds));
        let k3 = rhs(s + 0.5 * ds, add(y, k2, 0.5 * ds));
        let k4 = rhs(s + ds, add(y, k3, ds));
        let mid = add(y, k2, 0.5 * ds);
        let sm = s + 0.5 * ds;
        let eta = 1.0 - sm.powi(3);
        let deta = 3.0 * sm * sm * ds;
        v0 += mid[0] * eta * deta;
        v2 += mid[0] * eta.powi(3) * deta;
        for k in 0..2 {
            y[k] += ds / 6.0 * (k1[k] + 2.0 * k2[k] + 2.0 * k3[k] + k4[k]);
        }
        s += ds;
    }
    let v1 = 2.0 * std::f64::consts::PI * v0;
    Similarity {
        front: v1.powf(-3.0 / 8.0),
        moment_ratio: v2 / v0,
    }
}

fn add(y: [f64; 2], k: [f64; 2], h: f64) -> [f64; 2] {
    [y[0] + h * k[0], y[1] + h * k[1]]
}

#[test]
fn the_fixed_volume_solution_is_huppert_closed_form() {
    // Huppert's closed form for alpha = 0: phi proportional to (1 - eta^2)^(1/3), eta_N =
    // (2^10 / (3^4 pi^3))^(1/8) = 0.8939, moment ratio 3/7.
    let s = similarity(0.0);
    let want = (1024.0 / (81.0 * std::f64::consts::PI.powi(3))).powf(0.125);
    assert!((s.front / want - 1.0).abs() < 1e-4, "{} vs {want}", s.front);
    assert!(
        (s.moment_ratio / (3.0 / 7.0) - 1.0).abs() < 1e-4,
        "{}",
        s.moment_ratio
    );
}

#[test]
fn the_constant_flux_solution_has_huppert_front_constant() {
    // Huppert (1982) quotes eta_N = 0.715 for alpha = 1; the profile's moment ratio is a
    // little under the fixed volume's 3/7 (the fluid fed at the centre).
    let s = similarity(1.0);
    eprintln!(
        "alpha = 1: eta_N = {:.5}, moment ratio {:.5}",
        s.front, s.moment_ratio
    );
    assert!((s.front - 0.715).abs() < 0.002, "{}", s.front);
    assert!(
        s.moment_ratio > 0.35 && s.moment_ratio < 3.0 / 7.0,
        "{}",
        s.moment_ratio
    );
}
