//! Writes docs/figures/timing_c5.svg: position, velocity and acceleration against time of
//! the time-optimal trajectory along a blended 6-joint JAKA C5 path, with the C5's joint
//! limits as dashed lines, and prints the metrics of all three profiles on that path.
//!
//! Every limit comes from robots/jaka_c5.urdf (through `fieldtree_kinematics`), and the
//! blend is checked against a real motion check: position limits and the flange above the
//! table.
//!
//! Run: `cargo run -p fieldtree-timing --example c5_profile_figure`

use std::error::Error;
use std::path::PathBuf;

use fieldtree_kinematics::{Chain, jaka_c5};
use fieldtree_timing::{
    BlendOptions, JointLimits, JointPath, TimeOptimalOptions, Trajectory, TrajectoryMetrics,
    blend_corners, s_curve, time_optimal, trajectory_metrics, trapezoidal,
};
use plotters::prelude::*;

const DEVIATION: f64 = 0.1;
/// Largest joint-space step (L1 norm, rad) between two flange-height samples of a motion.
const FLANGE_CHECK_STEP: f64 = 0.02;
/// No point of the flange is further than this (m) from any joint axis: the sum of Table 4's
/// lengths beyond the shoulder, a2 + a3 + |d4| + d5 + d6. A joint step δ therefore moves the
/// flange by at most this times |δ|.
const FLANGE_REACH: f64 = jaka_c5::A2 + jaka_c5::A3 + jaka_c5::D4.abs() + jaka_c5::D5 + jaka_c5::D6;

/// A pick-and-place-like joint path inside every C5 joint range.
fn c5_path() -> Result<JointPath, Box<dyn Error>> {
    Ok(JointPath::from_states(&[
        [0.0, 1.2, -1.0, 1.4, 1.57, 0.0],
        [0.6, 1.0, -1.4, 1.9, 1.2, 0.4],
        [1.1, 1.4, -0.8, 1.0, 1.6, -0.3],
        [0.9, 0.8, -1.6, 2.2, 0.9, 0.8],
        [1.6, 1.1, -1.1, 1.5, 1.57, 0.2],
    ])?)
}

/// The motion check handed to the blender: is the straight joint motion `a` → `b` valid?
///
/// What it checks, soundly for the whole motion and not only at its ends:
/// * every joint stays within its URDF position limits shrunk by `margin` (a box is convex,
///   so the two ends decide; the margin covers the blend's arcs, which stray up to
///   `margin` from the chords they are checked as);
/// * the flange (link6's origin) stays above the table plane z = 0 of the base frame: its
///   height is evaluated by forward kinematics every [`FLANGE_CHECK_STEP`] of joint motion,
///   and each sample must clear the most the flange can drop before the next sample or
///   along the arc's deviation ([`FLANGE_REACH`] times the joint distance).
///
/// What it does **not** check: obstacles, self-collision, the links other than the
/// flange (the elbow and wrist may dip below the table), and any tool beyond the flange.
/// The arm's collision checker comes with the next issue.
fn limits_and_table_check<'a>(
    chain: &'a Chain,
    limits: &'a JointLimits,
    margin: f64,
) -> impl FnMut(&[f64], &[f64]) -> bool + 'a {
    let mut frames = chain.new_frames();
    let mut q = vec![0.0; chain.dof()];
    move |a: &[f64], b: &[f64]| {
        let inside = |state: &[f64]| {
            state
                .iter()
                .zip(limits.joints())
                .all(|(v, l)| *v >= l.lower + margin && *v <= l.upper - margin)
        };
        if !(inside(a) && inside(b)) {
            return false;
        }
        let joint_distance: f64 = a.iter().zip(b).map(|(a, b)| (b - a).abs()).sum();
        let steps = (joint_distance / FLANGE_CHECK_STEP).ceil().max(1.0) as usize;
        // Between samples the flange is within half a step's travel of one of them; the
        // arc it stands for is within `margin` per joint of this chord.
        let sqrt_joints = (a.len() as f64).sqrt();
        let clearance = FLANGE_REACH * (0.5 * joint_distance / steps as f64 + sqrt_joints * margin);
        (0..=steps).all(|k| {
            let f = k as f64 / steps as f64;
            for ((q, a), b) in q.iter_mut().zip(a).zip(b) {
                *q = a * (1.0 - f) + b * f;
            }
            chain.forward_kinematics(&q, &mut frames).is_ok()
                && frames.tip().translation.z > clearance
        })
    }
}

fn print_metrics(name: &str, metrics: &TrajectoryMetrics) {
    println!(
        "{name}: duration {:.3} s, peak |qdd| {:.3} rad/s^2, abrupt transitions {}, \
         integrated squared jerk {:.1} rad^2/s^5, energy proxy {:.3} rad^2/s^2",
        metrics.duration,
        metrics.max_peak_acceleration(),
        metrics.abrupt_transition_total(),
        metrics.integrated_squared_jerk,
        metrics.energy_proxy
    );
}

/// Re-checks the timed result itself at 1 ms: every state within the position limits and the
/// flange above the table (the blend check covers the geometry; this covers the sampling).
fn check_samples(
    trajectory: &Trajectory,
    chain: &Chain,
    limits: &JointLimits,
) -> Result<(), Box<dyn Error>> {
    let mut frames = chain.new_frames();
    let mut lowest = f64::INFINITY;
    for (t, state) in trajectory.sample_at_period(1e-3)? {
        if !limits.contains(state.position()) {
            return Err(format!(
                "t = {t} s: {:?} is outside the C5's limits",
                state.position()
            )
            .into());
        }
        chain.forward_kinematics(state.position(), &mut frames)?;
        lowest = lowest.min(frames.tip().translation.z);
    }
    if lowest <= 0.0 {
        return Err(format!("the flange reaches z = {lowest} m, below the table").into());
    }
    println!("every 1 ms state within the position limits; lowest flange height {lowest:.3} m");
    Ok(())
}

fn main() -> Result<(), Box<dyn Error>> {
    let c5 = jaka_c5::urdf_chain()?;
    let limits = c5.joint_limits();
    let path = c5_path()?;
    let options = BlendOptions::with_max_deviation(DEVIATION);
    let check = limits_and_table_check(&c5, limits, options.arc_check_tolerance);
    let blended = blend_corners(&path, options, check)?;
    println!(
        "blended: {} segments, {} corners left sharp by the motion check",
        blended.segment_count(),
        blended.stop_count()
    );
    let optimal = time_optimal(&blended, limits, TimeOptimalOptions::default())?;
    check_samples(&optimal, &c5, limits)?;
    let baseline = trapezoidal(&path, limits)?;
    // The S-curve uses the URDF's jerk limits (assumed, see robots/jaka_c5.md).
    let smooth = s_curve(&path, limits)?;
    print_metrics("trapezoidal", &trajectory_metrics(&baseline, 1e-3)?);
    print_metrics("s-curve", &trajectory_metrics(&smooth, 1e-3)?);
    print_metrics(
        "time-optimal, 0.1 rad blends",
        &trajectory_metrics(&optimal, 1e-3)?,
    );

    let out = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../docs/figures/timing_c5.svg");
    std::fs::create_dir_all(out.parent().ok_or("the output path has a parent")?)?;
    draw(&optimal, limits, &out)?;
    println!("wrote {}", out.display());
    Ok(())
}

fn draw(
    trajectory: &Trajectory,
    limits: &JointLimits,
    out: &PathBuf,
) -> Result<(), Box<dyn Error>> {
    let samples = trajectory.sample_at_period(2e-3)?;
    let duration = trajectory.duration();
    let root = SVGBackend::new(out, (900, 1000)).into_drawing_area();
    root.fill(&WHITE)?;
    let panels = root.split_evenly((3, 1));
    let colors = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(214, 39, 40),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
    ];
    // The largest rate limit over the joints (the URDF gives every joint the same).
    let largest = |pick: fn(&fieldtree_timing::JointLimit) -> f64| {
        limits.joints().iter().map(pick).fold(0.0, f64::max)
    };
    type Pick = fn(&fieldtree_timing::JointState, usize) -> f64;
    let quantities: [(&str, &str, Pick, Option<f64>); 3] = [
        ("position", "q [rad]", |s, j| s.position()[j], None),
        (
            "velocity",
            "dq/dt [rad/s]",
            |s, j| s.velocity()[j],
            Some(largest(|l| l.velocity)),
        ),
        (
            "acceleration",
            "d2q/dt2 [rad/s^2]",
            |s, j| s.acceleration()[j],
            Some(largest(|l| l.acceleration)),
        ),
    ];
    for (panel, (name, unit, pick, limit)) in panels.iter().zip(quantities) {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for (_, s) in &samples {
            for j in 0..6 {
                lo = lo.min(pick(s, j));
                hi = hi.max(pick(s, j));
            }
        }
        if let Some(l) = limit {
            lo = lo.min(-l);
            hi = hi.max(l);
        }
        let pad = 0.08 * (hi - lo);
        let title = match name {
            "position" => format!(
                "JAKA C5, time-optimal along 0.1 rad blends: joint {name} ({duration:.2} s)"
            ),
            _ => format!("joint {name}, limits from robots/jaka_c5.urdf dashed"),
        };
        let mut chart = ChartBuilder::on(panel)
            .caption(title, ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..duration, (lo - pad)..(hi + pad))?;
        chart
            .configure_mesh()
            .x_desc("t [s]")
            .y_desc(unit)
            .light_line_style(WHITE.mix(0.0))
            .draw()?;
        for (j, color) in colors.iter().enumerate() {
            chart
                .draw_series(LineSeries::new(
                    samples.iter().map(|(t, s)| (*t, pick(s, j))),
                    color.stroke_width(2),
                ))?
                .label(format!("joint{}", j + 1))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
                });
        }
        if let Some(l) = limit {
            for sign in [-1.0, 1.0] {
                chart.draw_series(DashedLineSeries::new(
                    vec![(0.0, sign * l), (duration, sign * l)],
                    8,
                    6,
                    BLACK.stroke_width(1),
                ))?;
            }
        }
        if name == "position" {
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()?;
        }
    }
    root.present()?;
    Ok(())
}
