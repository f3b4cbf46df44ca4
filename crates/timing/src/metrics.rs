//! Trajectory metrics, including the two the paper reports for the C5 arm (section 4.3):
//! abrupt joint transitions and peak joint acceleration.

use nalgebra::DVector;

use crate::error::{TimingError, fmt_value};
use crate::trajectory::{JointState, Trajectory};

/// The paper's abrupt-transition threshold: a joint moving more than 5° …
pub const ABRUPT_ANGLE: f64 = 5.0 * std::f64::consts::PI / 180.0;
/// … within one 0.1 s window.
pub const ABRUPT_WINDOW: f64 = 0.1;

/// Measurements of one trajectory; see [`trajectory_metrics`] for the exact definitions.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryMetrics {
    /// Total duration, s.
    pub duration: f64,
    /// Per joint, the largest |q̇ᵢ| (rad/s).
    pub peak_velocity: DVector<f64>,
    /// Per joint, the largest |q̈ᵢ| (rad/s²).
    pub peak_acceleration: DVector<f64>,
    /// Per joint, the number of 0.1 s windows in which the joint moved more than 5°.
    pub abrupt_transitions: Vec<usize>,
    /// Sum over joints of ∫ q⃛ᵢ² dt, from finite differences at `sample_period` (rad²/s⁵).
    pub integrated_squared_jerk: f64,
    /// Sum over joints of ∫ |q̇ᵢ q̈ᵢ| dt (rad²/s²): a proxy for mechanical effort, not a
    /// measured energy.
    pub energy_proxy: f64,
    /// Sampling period the sampled metrics were computed at, s.
    pub sample_period: f64,
}

impl TrajectoryMetrics {
    /// Abrupt transitions summed over joints.
    pub fn abrupt_transition_total(&self) -> usize {
        self.abrupt_transitions.iter().sum()
    }

    /// Largest peak acceleration over all joints, rad/s².
    pub fn max_peak_acceleration(&self) -> f64 {
        self.peak_acceleration.max()
    }
}

/// Measures `trajectory`, sampling it at `sample_period` (1 ms is a good default; the jerk
/// figure depends on it, see below).
///
/// Definitions:
/// * **duration**: from the start at rest to the end at rest.
/// * **peak |q̇ᵢ|, |q̈ᵢ|**: maximum over the samples and over both one-sided limits at every
///   piece boundary of the trajectory (where the acceleration steps), so the true peaks on
///   straight segments are found exactly whatever the period.
/// * **abrupt transitions** (paper, section 4.3: "a change in joint angle exceeding 5
///   degrees every 0.1 seconds"): the trajectory is cut into consecutive 0.1 s windows
///   starting at t = 0, the last one ending at the duration; a window counts once for each
///   joint with |qᵢ(window end) − qᵢ(window start)| > 5°.
/// * **integrated squared jerk**: Σᵢ Σₖ ((q̈ᵢ(tₖ₊₁) − q̈ᵢ(tₖ)) / hₖ)² hₖ over consecutive samples.
///   Trajectories limited in acceleration only have acceleration steps, whose jerk is a
///   Dirac impulse; each step contributes (Δq̈)²/h, so compare this figure only between
///   trajectories measured at the same period.
/// * **energy proxy**: Σᵢ ∫ |q̇ᵢ q̈ᵢ| dt by the trapezoidal rule on the samples. It grows
///   with the kinetic-energy changes of unit-inertia joints; it is a proxy, not a
///   measurement of the robot's electrical energy.
///
/// ```
/// use fieldtree_timing::{JointLimits, JointPath, trajectory_metrics, trapezoidal};
/// use nalgebra::DVector;
///
/// let path = JointPath::from_rows(&[vec![0.0], vec![1.0]])?;
/// let limits = JointLimits::new(DVector::from_element(1, 1.0), DVector::from_element(1, 1.0))?;
/// let metrics = trajectory_metrics(&trapezoidal(&path, &limits)?, 1e-3)?;
/// assert!((metrics.peak_velocity[0] - 1.0).abs() < 1e-9);
/// assert!((metrics.peak_acceleration[0] - 1.0).abs() < 1e-9);
/// # Ok::<(), fieldtree_timing::TimingError>(())
/// ```
///
/// # Errors
/// [`TimingError::InvalidParameter`] unless `sample_period` is finite and > 0.
pub fn trajectory_metrics(
    trajectory: &Trajectory,
    sample_period: f64,
) -> Result<TrajectoryMetrics, TimingError> {
    let times = trajectory.sample_times(sample_period)?;
    let n = trajectory.joint_count();
    let mut peak_velocity = DVector::zeros(n);
    let mut peak_acceleration = DVector::zeros(n);
    let mut update_peaks = |state: &JointState| {
        for j in 0..n {
            peak_velocity[j] = f64::max(peak_velocity[j], state.velocity[j].abs());
            peak_acceleration[j] = f64::max(peak_acceleration[j], state.acceleration[j].abs());
        }
    };
    let mut state = JointState::zeros(n);
    let mut previous = JointState::zeros(n);
    let mut jerk = 0.0;
    let mut energy = 0.0;
    for (k, t) in times.iter().enumerate() {
        trajectory.sample_into(*t, &mut state)?;
        update_peaks(&state);
        if k > 0 {
            let h = t - times[k - 1];
            if h > 0.0 {
                let effort = |s: &JointState| {
                    s.velocity
                        .iter()
                        .zip(s.acceleration.iter())
                        .map(|(v, a)| (v * a).abs())
                        .sum::<f64>()
                };
                energy += 0.5 * h * (effort(&previous) + effort(&state));
                jerk += (&state.acceleration - &previous.acceleration).norm_squared() / h;
            }
        }
        std::mem::swap(&mut state, &mut previous);
    }
    for boundary in trajectory.piece_boundary_states() {
        update_peaks(&boundary);
    }

    let mut abrupt_transitions = vec![0; n];
    let windows = (trajectory.duration() / ABRUPT_WINDOW).ceil() as usize;
    let mut window_start = trajectory.sample(0.0)?;
    for w in 1..=windows {
        let t_end = (w as f64 * ABRUPT_WINDOW).min(trajectory.duration());
        let window_end = trajectory.sample(t_end)?;
        for (j, count) in abrupt_transitions.iter_mut().enumerate() {
            if (window_end.position[j] - window_start.position[j]).abs() > ABRUPT_ANGLE {
                *count += 1;
            }
        }
        window_start = window_end;
    }
    if !(jerk.is_finite() && energy.is_finite()) {
        return Err(TimingError::InvalidParameter {
            field: "sample_period",
            value: fmt_value(sample_period),
            expected: "large enough for finite finite-difference jerk",
        });
    }
    Ok(TrajectoryMetrics {
        duration: trajectory.duration(),
        peak_velocity,
        peak_acceleration,
        abrupt_transitions,
        integrated_squared_jerk: jerk,
        energy_proxy: energy,
        sample_period,
    })
}
