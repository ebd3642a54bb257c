//! A constant-velocity Kalman filter for one axis (position and velocity), in plain `f64`.
//!
//! The tracker's model (white-acceleration process noise of the same strength on both axes,
//! isotropic measurement noise of the position, a covariance that starts diagonal) never couples
//! x and y: its 4 x 4 filter is exactly two of these 2 x 2 ones, with fewer operations and an
//! explicit order of every sum.

/// Position `p` (m), velocity `v` (m/s) and their covariance `[[pp, pv], [pv, vv]]` on one axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Axis {
    pub p: f64,
    pub v: f64,
    pub pp: f64,
    pub pv: f64,
    pub vv: f64,
}

impl Axis {
    /// At `p`, standing, with position variance `pp` and velocity variance `vv`.
    pub fn new(p: f64, pp: f64, vv: f64) -> Self {
        Self {
            p,
            v: 0.0,
            pp,
            pv: 0.0,
            vv,
        }
    }

    /// Predict `dt > 0` s ahead with white-acceleration noise of density `q = accel^2`.
    pub fn predict(&mut self, dt: f64, q: f64) {
        let dt2 = dt * dt;
        self.p += dt * self.v;
        let pp = self.pp + 2.0 * dt * self.pv + dt2 * self.vv + q * dt2 * dt / 3.0;
        let pv = self.pv + dt * self.vv + q * dt2 / 2.0;
        let vv = self.vv + q * dt;
        self.pp = pp;
        self.pv = pv;
        self.vv = vv;
    }

    /// The innovation variance of a position measurement with noise variance `r`.
    pub fn innovation_var(&self, r: f64) -> f64 {
        self.pp + r
    }

    /// Update with the position measurement `z` of noise variance `r`.
    pub fn update(&mut self, z: f64, r: f64) {
        let s = self.pp + r;
        let (kp, kv) = (self.pp / s, self.pv / s);
        let y = z - self.p;
        self.p += kp * y;
        self.v += kv * y;
        // (I - K H) P, kept symmetric.
        let pp = self.pp - kp * self.pp;
        let pv = self.pv - kp * self.pv;
        let vv = self.vv - kv * self.pv;
        self.pp = pp;
        self.pv = pv;
        self.vv = vv;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn learns_a_constant_velocity() {
        let mut a = Axis::new(0.0, 0.01, 1.0);
        for k in 1..=30 {
            a.predict(0.1, 0.25);
            a.update(0.08 * k as f64, 0.0025);
        }
        assert!((a.v - 0.8).abs() < 1e-3, "{a:?}");
        assert!(a.vv > 0.0 && a.pp > 0.0 && a.pp * a.vv > a.pv * a.pv);
    }
}
