//! The constant-velocity Kalman filter of one track (`docs/ALGORITHM.md`, "Tracking"): state
//! `(x, y, vx, vy)` in the odometry frame \[m, m/s\], white-noise acceleration, position
//! measurements.

use nalgebra::{Matrix2, Matrix2x4, Matrix4, Vector2, Vector4};

/// A track's state and covariance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CvFilter {
    /// `(x, y, vx, vy)` \[m, m/s\].
    pub x: Vector4<f64>,
    /// Covariance of `x`.
    pub p: Matrix4<f64>,
}

/// The measurement matrix: the position part of the state.
fn h() -> Matrix2x4<f64> {
    Matrix2x4::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0)
}

impl CvFilter {
    /// At `z` \[m\], at rest, with position and speed standard deviations `pos_std` \[m\] and
    /// `vel_std` \[m/s\].
    pub fn new(z: [f64; 2], pos_std: f64, vel_std: f64) -> Self {
        let (a, b) = (pos_std * pos_std, vel_std * vel_std);
        CvFilter {
            x: Vector4::new(z[0], z[1], 0.0, 0.0),
            p: Matrix4::from_diagonal(&Vector4::new(a, a, b, b)),
        }
    }

    /// Predict over `dt` \[s\] (>= 0) with white acceleration of standard deviation `accel_std`
    /// \[m/s^2\] (the discretised continuous model: `Q = q [dt^3/3, dt^2/2; dt^2/2, dt]` per axis).
    pub fn predict(&mut self, dt: f64, accel_std: f64) {
        if dt <= 0.0 {
            return;
        }
        let mut f = Matrix4::identity();
        f[(0, 2)] = dt;
        f[(1, 3)] = dt;
        let q = accel_std * accel_std;
        let (q11, q12, q22) = (q * dt.powi(3) / 3.0, q * dt * dt / 2.0, q * dt);
        let qm = Matrix4::new(
            q11, 0.0, q12, 0.0, //
            0.0, q11, 0.0, q12, //
            q12, 0.0, q22, 0.0, //
            0.0, q12, 0.0, q22,
        );
        self.x = f * self.x;
        self.p = f * self.p * f.transpose() + qm;
    }

    /// The innovation of measurement `z` and its covariance with measurement variance `r`
    /// \[m^2\].
    fn innovation(&self, z: [f64; 2], r: f64) -> (Vector2<f64>, Matrix2<f64>) {
        let y = Vector2::new(z[0] - self.x[0], z[1] - self.x[1]);
        let s = self.p.fixed_view::<2, 2>(0, 0).into_owned() + Matrix2::identity() * r;
        (y, s)
    }

    /// The squared Mahalanobis distance of `z` from the predicted position (the gate's
    /// measure); `None` when the innovation covariance is singular.
    pub fn distance2(&self, z: [f64; 2], r: f64) -> Option<f64> {
        let (y, s) = self.innovation(z, r);
        s.try_inverse().map(|si| (y.transpose() * si * y)[(0, 0)])
    }

    /// The Kalman update with measurement `z` of variance `r` (Joseph form, so the covariance
    /// stays symmetric and positive).
    pub fn update(&mut self, z: [f64; 2], r: f64) {
        let (y, s) = self.innovation(z, r);
        let Some(si) = s.try_inverse() else { return };
        let h = h();
        let k = self.p * h.transpose() * si;
        self.x += k * y;
        let i_kh = Matrix4::identity() - k * h;
        self.p = i_kh * self.p * i_kh.transpose() + k * (Matrix2::identity() * r) * k.transpose();
    }

    /// The variance \[m^2/s^2\] of the speed along the unit direction `u`.
    pub fn speed_variance_along(&self, u: [f64; 2]) -> f64 {
        let v = self.p.fixed_view::<2, 2>(2, 2);
        u[0] * u[0] * v[(0, 0)] + 2.0 * u[0] * u[1] * v[(0, 1)] + u[1] * u[1] * v[(1, 1)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_steady_walk_is_learnt_and_the_covariance_stays_symmetric() {
        let mut f = CvFilter::new([0.0, 0.0], 0.05, 1.0);
        let v = [1.0, -0.5];
        for k in 1..=20 {
            let t = k as f64 * 0.1;
            f.predict(0.1, 1.0);
            f.update([v[0] * t, v[1] * t], 0.05 * 0.05);
        }
        assert!(
            (f.x[2] - v[0]).abs() < 0.05 && (f.x[3] - v[1]).abs() < 0.05,
            "{:?}",
            f.x
        );
        assert!((f.p - f.p.transpose()).abs().max() < 1e-12);
        assert!(f.speed_variance_along([1.0, 0.0]) > 0.0);
        // a measurement 1 m off the prediction is far outside a 99 % gate
        let d2 = f.distance2([f.x[0] + 1.0, f.x[1]], 0.05 * 0.05).unwrap();
        assert!(d2 > 9.21, "{d2}");
        // a zero step predicts nothing
        let before = f;
        f.predict(0.0, 1.0);
        assert_eq!(f, before);
    }
}
