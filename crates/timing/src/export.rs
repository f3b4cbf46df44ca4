//! CSV and JSON export of a trajectory sampled at a fixed control period.

use serde::Serialize;

use crate::error::TimingError;
use crate::trajectory::{JointState, Trajectory};

/// One sampled state in the JSON export.
#[derive(Serialize)]
struct JsonSample<'a> {
    t: f64,
    position: &'a [f64],
    velocity: &'a [f64],
    acceleration: &'a [f64],
}

#[derive(Serialize)]
struct JsonTrajectory<'a> {
    joint_names: &'a [&'a str],
    units: JsonUnits,
    period: f64,
    duration: f64,
    samples: Vec<JsonSample<'a>>,
}

#[derive(Serialize)]
struct JsonUnits {
    time: &'static str,
    position: &'static str,
    velocity: &'static str,
    acceleration: &'static str,
}

fn check_names(trajectory: &Trajectory, joint_names: &[&str]) -> Result<(), TimingError> {
    if joint_names.len() != trajectory.joint_count() {
        return Err(TimingError::JointNameCount {
            expected: trajectory.joint_count(),
            found: joint_names.len(),
        });
    }
    Ok(())
}

fn csv_field(name: &str) -> String {
    if name.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", name.replace('"', "\"\""))
    } else {
        name.to_string()
    }
}

/// CSV with a header `time,<joint>_position…,<joint>_velocity…,<joint>_acceleration…` and
/// one row per sample at [`Trajectory::sample_times`]`(period)`; seconds, rad, rad/s,
/// rad/s². Joint names containing commas, quotes or newlines are quoted.
///
/// ```
/// use fieldtree_timing::{DEFAULT_CONTROL_PERIOD, JointPath, rate_limits, to_csv, trapezoidal};
/// let path = JointPath::from_states(&[[0.0], [1.0]])?;
/// let limits = rate_limits(&[1.0], &[1.0])?;
/// let csv = to_csv(&trapezoidal(&path, &limits)?, &["joint_1"], DEFAULT_CONTROL_PERIOD)?;
/// assert!(csv.starts_with("time,joint_1_position,joint_1_velocity,joint_1_acceleration\n"));
/// # Ok::<(), fieldtree_timing::TimingError>(())
/// ```
///
/// # Errors
/// [`TimingError::JointNameCount`] when the names do not match the joint count;
/// [`TimingError::InvalidParameter`] for a bad `period`.
pub fn to_csv(
    trajectory: &Trajectory,
    joint_names: &[&str],
    period: f64,
) -> Result<String, TimingError> {
    check_names(trajectory, joint_names)?;
    let times = trajectory.sample_times(period)?;
    let mut state = JointState::zeros(trajectory.joint_count());
    let mut out = String::from("time");
    for suffix in ["position", "velocity", "acceleration"] {
        for name in joint_names {
            out.push(',');
            out.push_str(&csv_field(&format!("{name}_{suffix}")));
        }
    }
    out.push('\n');
    for t in times {
        trajectory.sample_into(t, &mut state)?;
        // `{:?}` prints the shortest text that parses back to the same f64.
        out.push_str(&format!("{t:?}"));
        for vector in [state.position(), state.velocity(), state.acceleration()] {
            for v in vector {
                out.push_str(&format!(",{v:?}"));
            }
        }
        out.push('\n');
    }
    Ok(out)
}

/// JSON object `{joint_names, units, period, duration, samples: [{t, position, velocity,
/// acceleration}]}` with the samples at [`Trajectory::sample_times`]`(period)`.
///
/// ```
/// use fieldtree_timing::{JointPath, rate_limits, to_json, trapezoidal};
/// let path = JointPath::from_states(&[[0.0], [1.0]])?;
/// let limits = rate_limits(&[1.0], &[1.0])?;
/// let json = to_json(&trapezoidal(&path, &limits)?, &["joint_1"], 0.008)?;
/// assert!(json.contains("\"joint_names\":[\"joint_1\"]"));
/// # Ok::<(), fieldtree_timing::TimingError>(())
/// ```
///
/// # Errors
/// As [`to_csv`].
pub fn to_json(
    trajectory: &Trajectory,
    joint_names: &[&str],
    period: f64,
) -> Result<String, TimingError> {
    check_names(trajectory, joint_names)?;
    let samples = trajectory.sample_at_period(period)?;
    let document = JsonTrajectory {
        joint_names,
        units: JsonUnits {
            time: "s",
            position: "rad",
            velocity: "rad/s",
            acceleration: "rad/s^2",
        },
        period,
        duration: trajectory.duration(),
        samples: samples
            .iter()
            .map(|(t, s)| JsonSample {
                t: *t,
                position: s.position(),
                velocity: s.velocity(),
                acceleration: s.acceleration(),
            })
            .collect(),
    };
    serde_json::to_string(&document).map_err(|e| TimingError::Export(e.to_string()))
}
