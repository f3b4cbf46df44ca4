//! The paper's figures as SVG (plotters' SVG backend): Figure 3's
//! environments, and Figures 4 and 5's search trees and paths.
//!
//! Colours follow the paper: search tree blue, path red, start purple, goal
//! cyan; obstacles are filled grey.

use fieldtree::planners::{PlanError, Tree};
use fieldtree::{Algorithm, RunRecord};
use plotters::prelude::*;

use crate::reproduce::ScenarioResults;

const SIZE: (u32, u32) = (720, 720);
const TREE: RGBColor = RGBColor(40, 90, 220);
const PATH: RGBColor = RGBColor(220, 30, 30);
const START: RGBColor = RGBColor(140, 40, 180);
const GOAL: RGBColor = RGBColor(0, 200, 220);
const OBSTACLE: RGBColor = RGBColor(150, 150, 150);

/// What to draw over the map.
struct Overlay<'a> {
    tree: Option<&'a Tree<2>>,
    path: Option<&'a [[f64; 2]]>,
}

fn draw(r: &ScenarioResults, title: &str, overlay: Overlay<'_>) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        let e = |e: DrawingAreaErrorKind<_>| format!("drawing {title}: {e}");
        root.fill(&WHITE).map_err(e)?;
        let bounds = r.scenario.spec.world.bounds;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(bounds.min[0]..bounds.max[0], bounds.min[1]..bounds.max[1])
            .map_err(e)?;
        let unit = &r.scenario.spec.units.length;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(format!("x ({unit})"))
            .y_desc(format!("y ({unit})"))
            .draw()
            .map_err(e)?;
        chart
            .draw_series(r.scenario.world.obstacles().iter().map(|o| {
                let pts: Vec<(f64, f64)> = o.vertices().iter().map(|v| (v[0], v[1])).collect();
                Polygon::new(pts, OBSTACLE.filled())
            }))
            .map_err(e)?;
        if let Some(tree) = overlay.tree {
            chart
                .draw_series(tree.edges().map(|(a, b)| {
                    PathElement::new(vec![(a[0], a[1]), (b[0], b[1])], TREE.stroke_width(1))
                }))
                .map_err(e)?;
        }
        if let Some(path) = overlay.path {
            chart
                .draw_series(std::iter::once(PathElement::new(
                    path.iter().map(|q| (q[0], q[1])).collect::<Vec<_>>(),
                    PATH.stroke_width(3),
                )))
                .map_err(e)?;
        }
        let p = &r.scenario.spec.problem;
        chart
            .draw_series([
                Circle::new((p.start[0], p.start[1]), 7, START.filled()),
                Circle::new((p.goal[0], p.goal[1]), 7, GOAL.filled()),
            ])
            .map_err(e)?;
        root.present().map_err(e)?;
    }
    Ok(svg)
}

/// A one-line account of a run for a figure title.
fn outcome_note(run: &RunRecord) -> String {
    match (&run.outcome, &run.metrics) {
        (Ok(_), Some(m)) => format!("{:.0} px, {} iterations", m.length, run.iterations),
        (Err(PlanError::LocalMinimum { .. }), _) => "failed: local minimum".into(),
        (Err(PlanError::Oscillation { .. }), _) => "failed: oscillation".into(),
        (Err(PlanError::StepCollides { .. }), _) => "failed: step into obstacle".into(),
        (Err(_), _) => "failed: no path".into(),
        (Ok(_), None) => String::new(),
    }
}

/// File name of a scenario's environment figure.
pub fn environment_file(scenario: &str) -> String {
    format!("{scenario}_environment.svg")
}

/// File name of one algorithm's figure.
pub fn algorithm_file(scenario: &str, algorithm: Algorithm) -> String {
    format!("{scenario}_{}.svg", algorithm.name())
}

/// The environment, then each algorithm's first run (its lowest seed).
pub fn scenario_figures(r: &ScenarioResults) -> Result<Vec<(String, String)>, String> {
    let name = r.scenario.name();
    let title = &r.scenario.spec.scenario.title;
    let mut out = vec![(
        environment_file(name),
        draw(
            r,
            title,
            Overlay {
                tree: None,
                path: None,
            },
        )?,
    )];
    for &alg in &r.scenario.spec.scenario.algorithms {
        let Some(run) = r.of(alg).next() else {
            continue;
        };
        let (tree, path) = match &run.outcome {
            Ok(s) => (Some(&s.tree), Some(s.path.as_slice())),
            Err(PlanError::IterationsExhausted { tree, .. }) => (Some(tree), None),
            Err(e) => (None, e.partial_path()),
        };
        // APF's "tree" is its own descent: drawing it would double the path.
        let tree = if alg == Algorithm::Apf { None } else { tree };
        let heading = format!(
            "{name}: {} (seed {}), {}",
            alg.paper_name(),
            run.seed,
            outcome_note(run)
        );
        out.push((
            algorithm_file(name, alg),
            draw(r, &heading, Overlay { tree, path })?,
        ));
    }
    Ok(out)
}
