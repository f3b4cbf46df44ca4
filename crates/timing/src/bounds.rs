//! Rigorous per-piece upper bounds on joint speed and acceleration, used to certify a
//! trajectory against its limits at every time rather than only at grid points.
//!
//! On a piece, x(s) = ṡ² is linear in s and u = s̈ is constant. For a function f of s on an
//! interval of length Δ, |f| ≤ max(|f(s₀)|, |f(s₁)|) + Δ²/8 · max|f''| (linear interpolation
//! error). On a circular arc of radius r, every component of the n-th arc-length derivative
//! of q is at most r^(1−n) in magnitude, which gives, per joint i:
//!
//! * f = q̇ᵢ² = q'ᵢ² x: |f''| ≤ 4 x_max / r² + 8 |u| / r,
//! * g = q̈ᵢ = q'ᵢ u + q''ᵢ x: |g''| ≤ 5 |u| / r² + x_max / r³.
//!
//! On straight segments q' is constant and q'' = 0, so both terms vanish and the end values
//! are exact bounds.

use crate::geometry::Segment;
use crate::limits::JointLimits;
use crate::trajectory::Piece;

/// Largest (bound on |q̇ᵢ|) / vᵢ and (bound on |q̈ᵢ|) / aᵢ over all joints and pieces. Both at
/// most 1 means the trajectory is within its limits at every time.
pub(crate) fn limit_ratios(
    segments: &[Segment],
    pieces: &[Piece],
    limits: &JointLimits,
) -> (f64, f64) {
    let n = limits.joint_count();
    let mut q = vec![0.0; n];
    let (mut d1_start, mut d2_start) = (vec![0.0; n], vec![0.0; n]);
    let (mut d1_end, mut d2_end) = (vec![0.0; n], vec![0.0; n]);
    let mut velocity_ratio: f64 = 0.0;
    let mut acceleration_ratio: f64 = 0.0;
    for piece in pieces {
        let segment = &segments[piece.segment];
        segment.evaluate(piece.s_start, &mut q, &mut d1_start, &mut d2_start);
        segment.evaluate(piece.s_end, &mut q, &mut d1_end, &mut d2_end);
        let x_start = piece.speed_start * piece.speed_start;
        let x_end = piece.speed_end * piece.speed_end;
        let x_max = x_start.max(x_end);
        let u = piece.path_acceleration;
        let r = segment.radius();
        let delta = piece.s_end - piece.s_start;
        let (velocity_slack, acceleration_slack) = if r.is_finite() {
            let w = delta * delta / 8.0;
            (
                w * (4.0 * x_max / (r * r) + 8.0 * u.abs() / r),
                w * (5.0 * u.abs() / (r * r) + x_max / (r * r * r)),
            )
        } else {
            (0.0, 0.0)
        };
        for j in 0..n {
            let speed_sq = (d1_start[j] * d1_start[j] * x_start).max(d1_end[j] * d1_end[j] * x_end)
                + velocity_slack;
            velocity_ratio = velocity_ratio.max(speed_sq.sqrt() / limits.velocity()[j]);
            let acceleration = (d1_start[j] * u + d2_start[j] * x_start)
                .abs()
                .max((d1_end[j] * u + d2_end[j] * x_end).abs())
                + acceleration_slack;
            acceleration_ratio = acceleration_ratio.max(acceleration / limits.acceleration()[j]);
        }
    }
    (velocity_ratio, acceleration_ratio)
}
