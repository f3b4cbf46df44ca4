//! Writes docs/figures/timing_c5.svg: position, velocity and acceleration against time of
//! the time-optimal trajectory along a blended 6-joint JAKA C5 path, with the assumed joint
//! limits as dashed lines, and prints the metrics of all three profiles on that path.
//!
//! Run: `cargo run -p fieldtree-timing --example c5_profile_figure`

use std::error::Error;
use std::f64::consts::PI;
use std::path::PathBuf;

use fieldtree_timing::{
    BlendOptions, JointLimits, JointPath, TimeOptimalOptions, Trajectory, TrajectoryMetrics,
    blend_corners, s_curve, time_optimal, trajectory_metrics, trapezoidal,
};
use nalgebra::DVector;
use plotters::prelude::*;

/// Assumed C5 limits, as in robots/jaka_c5.urdf: 180°/s and 720°/s² on every joint.
const VELOCITY_LIMIT: f64 = PI;
const ACCELERATION_LIMIT: f64 = 4.0 * PI;
/// Assumed jerk limit for the S-curve line (JAKA publishes none): full acceleration in 0.1 s.
const JERK_LIMIT: f64 = 40.0 * PI;
const DEVIATION: f64 = 0.1;

/// A pick-and-place-like joint path inside every C5 joint range.
fn c5_path() -> JointPath {
    JointPath::from_rows(&[
        vec![0.0, 1.2, -1.0, 1.4, 1.57, 0.0],
        vec![0.6, 1.0, -1.4, 1.9, 1.2, 0.4],
        vec![1.1, 1.4, -0.8, 1.0, 1.6, -0.3],
        vec![0.9, 0.7, -1.6, 2.2, 0.9, 0.8],
        vec![1.6, 1.1, -1.1, 1.5, 1.57, 0.2],
    ])
    .expect("the path is finite and rectangular")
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

fn main() -> Result<(), Box<dyn Error>> {
    let path = c5_path();
    let limits = JointLimits::new(
        DVector::from_element(6, VELOCITY_LIMIT),
        DVector::from_element(6, ACCELERATION_LIMIT),
    )?;
    let blended = blend_corners(
        &path,
        BlendOptions::with_max_deviation(DEVIATION),
        |_, _| true,
    )?;
    let optimal = time_optimal(&blended, &limits, TimeOptimalOptions::default())?;
    let baseline = trapezoidal(&path, &limits)?;
    let smooth = s_curve(&path, &limits, &DVector::from_element(6, JERK_LIMIT))?;
    print_metrics("trapezoidal", &trajectory_metrics(&baseline, 1e-3)?);
    print_metrics("s-curve", &trajectory_metrics(&smooth, 1e-3)?);
    print_metrics(
        "time-optimal, 0.1 rad blends",
        &trajectory_metrics(&optimal, 1e-3)?,
    );

    let out = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../docs/figures/timing_c5.svg");
    std::fs::create_dir_all(out.parent().expect("has a parent"))?;
    draw(&optimal, &out)?;
    println!("wrote {}", out.display());
    Ok(())
}

fn draw(trajectory: &Trajectory, out: &PathBuf) -> Result<(), Box<dyn Error>> {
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
    type Pick = fn(&fieldtree_timing::JointState, usize) -> f64;
    let quantities: [(&str, &str, Pick, Option<f64>); 3] = [
        ("position", "q [rad]", |s, j| s.position[j], None),
        (
            "velocity",
            "dq/dt [rad/s]",
            |s, j| s.velocity[j],
            Some(VELOCITY_LIMIT),
        ),
        (
            "acceleration",
            "d2q/dt2 [rad/s^2]",
            |s, j| s.acceleration[j],
            Some(ACCELERATION_LIMIT),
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
            _ => format!("joint {name}, assumed limits dashed"),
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
